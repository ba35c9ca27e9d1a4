// The die's narrowest opening: mesh2sdf measures it into the grid (sdfgrid/thin_features.h,
// opening_measurement.h), and a coarse-grained die fill refuses parcels that cannot pass it
// (solver/diefill/die_opening_check.h). The die is a plate with a box cavity of known width.
#include <unistd.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/error.h"
#include "sdfgrid/grid_io.h"
#include "sdfgrid/grid_validation.h"
#include "solver/diefill/die_opening_check.h"
#include "solver/engine/simulation.h"
#include "tests/solver_test_support.h"
#include "tests/test_meshes.h"
#include "tests/tool_run.h"

namespace sdfdem {
namespace {

constexpr double kSlotMm = 3.0;  // the cavity's width (y); it is 8 mm long (x), 4 mm deep

// The plate [−30, 30] × [−15, 15] × [−6, 0] mm with the 8 × 3 × 4 mm cavity, made by mesh2sdf
// (voxel 0.25 mm; band 2.5 mm, for parcels up to 3.3 mm) with `search` as --opening-search.
std::filesystem::path slotDie(const std::string& search) {
    // Per process: ctest runs the tests of this file side by side.
    const auto dir =
        test::freshDirectory("die_opening_" + search + "_" + std::to_string(::getpid()));
    test::writeObj(dir / "die.obj", test::makeBoxDie(30, 15, 6, 4, 0.5 * kSlotMm, 4));
    const auto r = test::runTool("mesh2sdf",
                                 (dir / "die.obj").string() + " -o " + (dir / "die.vdb").string() +
                                     " --unit mm --voxel 0.25mm --band 2.5mm --name die " +
                                     "--opening-search " + search,
                                 dir);
    EXPECT_EQ(r.code, 0) << r.err;
    return dir / "die.vdb";
}

TEST(DieOpening, Mesh2sdfRecordsTheCavitysWidthAsTheNarrowestOpening) {
    initializeOpenVdb();
    const WallGrid die = loadWallGrid(slotDie("32vox"), "die");
    ASSERT_TRUE(die.opening.has_value());
    EXPECT_DOUBLE_EQ(die.opening->searchM, 32 * 0.25e-3);
    ASSERT_TRUE(die.opening->found());
    // Two parallel faces 12 voxels apart: the ray across them is exact to the interpolation.
    EXPECT_NEAR(die.opening->narrowestM, kSlotMm * 1e-3, 0.1 * 0.25e-3);
    EXPECT_NEAR(die.opening->atM.y(), 0.0, 0.25e-3);  // between the long walls
    EXPECT_LT(die.opening->atM.z(), 0.0);             // inside the cavity
    EXPECT_GT(die.opening->atM.z(), -4e-3);

    const WallGrid narrowSearch = loadWallGrid(slotDie("2mm"), "die");
    ASSERT_TRUE(narrowSearch.opening.has_value());
    EXPECT_FALSE(narrowSearch.opening->found());  // none narrower than 2 mm
    EXPECT_FALSE(loadWallGrid(slotDie("0"), "die").opening.has_value());
}

// A die fill's walls and one parcel of the powder (`original` at λ = 1) above the plate.
Scenario slotScenario(const std::filesystem::path& die, double lambda, double original) {
    Scenario s = test::baseScenario(1e-6, 0.01, 1e3);
    s.domain.min = {-0.032, -0.017, -0.01};
    s.domain.max = {0.032, 0.017, 0.02};
    s.walls = {test::gridWall("table", die)};
    s.materials[0].coarseGrain = lambda;
    s.materials[0].whereCoarseGrain = "fill.toml:12: [[material]] 'glass' key coarse_grain";
    s.insertions = {test::listInsertion({{0.02, 0.0, 0.005}}, lambda * original)};
    s.dieFill.enabled = true;
    s.dieFill.dieWall = "table";
    return s;
}

// The warnings of the check for a die grid and λ; its refusal as an exception.
std::vector<std::string> checkSlot(const std::filesystem::path& die, double lambda,
                                   double original = 1.1e-3) {
    const Scenario s = slotScenario(die, lambda, original);
    const Simulation sim(s);
    std::vector<std::string> warnings;
    checkParcelsPassDieOpening(s, sim, [&](const std::string& w) { warnings.push_back(w); });
    return warnings;
}

TEST(DieOpening, ParcelsWiderThanTheOpeningAreRefusedAtTheRatio) {
    const auto die = slotDie("32vox");
    try {
        checkSlot(die, 3.0);  // parcels of 3.3 mm
        FAIL() << "parcels wider than the opening were taken";
    } catch (const UsageError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("fill.toml:12: [[material]] 'glass' key coarse_grain: parcels up to "
                            "3.3 mm (λ = 3 × 1.1 mm) cannot pass the narrowest opening of die "
                            "'table', 3"),
                  std::string::npos)
            << what;
        // λ at most 3.0 / 1.1 = 2.727...: the advice keeps the parcels narrower than that.
        EXPECT_NE(std::string(e.hint()).find("coarse_grain = 2.72 or less"), std::string::npos)
            << e.hint();
    }
    // A powder whose own particles are wider than the opening: no λ helps.
    try {
        checkSlot(die, 1.05, 3.05e-3);
        FAIL() << "parcels wider than the opening were taken";
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.hint()).find("the powder's own largest particles, 3.05 mm, do "
                                             "not pass it either"),
                  std::string::npos)
            << e.hint();
    }
}

TEST(DieOpening, FewParcelsAcrossOrNoRecordIsAWarningAndLambdaOneIsNotChecked) {
    const auto die = slotDie("32vox");
    const auto few = checkSlot(die, 1.5);  // 1.65 mm parcels: 1.8 across 3 mm
    ASSERT_EQ(few.size(), 1u);
    EXPECT_NE(few[0].find("holds 1.8 parcels of 1.65 mm across"), std::string::npos) << few[0];
    // 3 mm holds fewer than 3 of the powder's own 1.1 mm: no λ ≥ 1 to advise.
    EXPECT_NE(few[0].find("even the powder's own particles are fewer than 3 across"),
              std::string::npos)
        << few[0];
    EXPECT_TRUE(checkSlot(die, 1.0).empty());

    const auto unknown = checkSlot(slotDie("2mm"), 3.0);
    ASSERT_EQ(unknown.size(), 1u);
    EXPECT_NE(unknown[0].find("measured up to 2 mm"), std::string::npos) << unknown[0];
    const auto none = checkSlot(slotDie("0"), 3.0);
    ASSERT_EQ(none.size(), 1u);
    EXPECT_NE(none[0].find("records no narrowest opening"), std::string::npos) << none[0];
}

}  // namespace
}  // namespace sdfdem
