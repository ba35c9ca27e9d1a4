// The die-filling measurements against answers known independently (docs/diefill.md):
// counting the mass in the die against particles placed by hand, the cavity volume integrated
// from the grid against the cavity's analytic volume, and the bulk density against lattice
// packings of known fraction.
#include <cmath>

#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "solver/diefill/die_fill.h"
#include "solver/diefill/die_fill_fields.h"
#include "solver/diefill/die_fill_pictures.h"
#include "solver/diefill/die_fill_record.h"
#include "solver/engine/simulation.h"
#include "solver/output/hdf5_file.h"
#include "tests/solver_test_support.h"
#include "tests/test_meshes.h"
#include "tests/tool_run.h"

namespace sdfdem {
namespace {

using test::baseScenario;
using test::gridWall;
using test::listInsertion;
using test::smallDie;
using test::smallFillScenario;

constexpr double kD = 1e-3;

Scenario dieScenario(const std::vector<Vec3Spec>& positions) {
    Scenario s = baseScenario(1e-6, 0.01, 1e3);
    s.domain.min = {-0.032, -0.017, -0.01};
    s.domain.max = {0.032, 0.017, 0.02};
    s.walls = {gridWall("table", smallDie().die), gridWall("shoe", smallDie().shoe)};
    s.insertions = {listInsertion(positions, kD)};
    s.dieFill.enabled = true;
    s.dieFill.dieWall = "table";
    s.dieFill.shoeWall = "shoe";
    s.dieFill.cavityMin = {-0.006, -0.005, -0.005};
    s.dieFill.cavityMax = {0.006, 0.005, 0.0};
    s.dieFill.shoeInnerMin = {-0.006, -0.006, 0.0};
    s.dieFill.shoeInnerMax = {0.006, 0.006, 0.008};
    s.dieFill.stroke = 0.01;
    s.dieFill.where = "test [die_fill]";
    return s;
}

TEST(DieFill, CavityVolumeFromTheGridIsTheCavitysVolume) {
    Scenario s = dieScenario({{0, 0, 0.002}});
    Simulation sim(s);
    sim.initialize();
    DieFill fill(s, sim);
    const double analytic = 8e-3 * 6e-3 * 4e-3;
    // The smoothed step integrates a box exactly up to its edges and corners: O(h²) relative.
    EXPECT_NEAR(fill.cavityVolume(), analytic, 2e-3 * analytic);
}

TEST(DieFill, CountsEachHandPlacedParticleWhereItIs) {
    // 3 in the cavity (one touching its floor, one just below the table top), 2 in the shoe,
    // 2 on the table outside the shoe, 2 fallen off the table's edges (x = ±30 mm, y = 15 mm)
    // below its top; the die's opening is under the shoe here.
    const std::vector<Vec3Spec> positions = {
        {0.0, 0.0, -0.0035},   {0.002, 0.001, -0.002},   {-0.003, 0.0, -0.0005},  // die
        {0.004, 0.004, 0.003}, {-0.004, -0.004, 0.0006},                          // shoe
        {0.010, 0.0, 0.0006},  {0.0, -0.012, 0.0006},                             // table
        {0.0312, 0.0, -0.002}, {-0.010, 0.0158, -0.004}};                         // off the table
    Scenario s = dieScenario(positions);
    Simulation sim(s);
    sim.initialize();
    DieFill fill(s, sim);
    const MassBalance b = fill.massBalance(sim);
    EXPECT_EQ(b.inDie, 3u);
    EXPECT_EQ(b.inShoe, 2u);
    EXPECT_EQ(b.onTable, 2u);
    EXPECT_EQ(b.offTable, 2u);
    EXPECT_EQ(b.elsewhere, 0u);
    EXPECT_EQ(b.inserted, 9u);
    EXPECT_TRUE(b.exact());
    const double m = 2500.0 * M_PI / 6.0 * kD * kD * kD;
    EXPECT_NEAR(b.dieMass, 3 * m, 1e-12 * m);
}

// Spheres resting on the die's floor, one of them under another: the floor load map holds
// their weight, each in the bin under it, and nothing where no sphere rests.
TEST(DieFill, TheFloorLoadMapHoldsTheWeightOfWhatRestsOnTheFloorWhereItRests) {
    const std::vector<Vec3Spec> positions = {{0.0005, 0.0005, -0.0035},
                                             {0.0025, 0.0015, -0.0035},
                                             {-0.0025, -0.0015, -0.0035},
                                             {-0.0025, -0.0015, -0.0025}};
    Scenario s = dieScenario(positions);
    s.simulation.endTime = 0.02;
    for (MaterialSpec& m : s.materials) m.restitution = 0.3;
    Simulation sim(s);
    sim.initialize();
    while (sim.time() < s.simulation.endTime) sim.step();
    DieFill fill(s, sim);
    const double bin = 1e-3;
    const Field2 load = computeFillMaps(fill, sim, 0.5 * bin).floorLoad;
    ASSERT_NEAR(load.du, bin, 1e-12);
    const double weight = 2500.0 * M_PI / 6.0 * kD * kD * kD * 9.81;
    double total = 0.0;
    for (double p : load.value) total += p * load.du * load.dv;
    EXPECT_NEAR(total, 4.0 * weight, 1e-6 * weight);
    auto at = [&](double x, double y) {
        return load.at(static_cast<int>(std::floor((x - load.u0) / load.du)),
                       static_cast<int>(std::floor((y - load.v0) / load.dv))) *
               load.du * load.dv;
    };
    EXPECT_NEAR(at(0.0005, 0.0005), weight, 1e-6 * weight);
    EXPECT_NEAR(at(0.0025, 0.0015), weight, 1e-6 * weight);
    EXPECT_NEAR(at(-0.0025, -0.0015), 2.0 * weight, 1e-6 * weight);
    EXPECT_EQ(at(-0.0015, 0.0015), 0.0);
}

TEST(DieFill, FrontProjectedAreaOfOneLayerIsNPiRSquaredAndItsProfileTheLayersTop) {
    // One layer of 4 × 3 spheres in the shoe, 2.3 r apart in x and z, one behind another in
    // y at random, so that the front view sees 12 disjoint discs; plus a sphere on the table
    // outside the shoe, which the measurement must not see.
    const double r = 0.5 * kD;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> depth(-0.004, 0.004);
    std::vector<Vec3Spec> positions;
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k)
            positions.push_back({-0.004 + 2.3 * r * i, depth(rng), 0.002 + 2.3 * r * k});
    positions.push_back({0.010, 0.0, 0.0006});
    Scenario s = dieScenario(positions);
    Simulation sim(s);
    sim.initialize();
    DieFill fill(s, sim);
    Field2 profile;
    const double area = frontProjectedArea(fill, sim, &profile);
    EXPECT_NEAR(area / (12 * M_PI * r * r), 1.0, 0.01);
    // The surface height over the middle of a column is the top sphere's top above the table.
    const double top = 0.002 + 2.3 * r * 2 + r;
    const int column = static_cast<int>((-0.004 + 0.006) / profile.du);  // x = −4 mm
    ASSERT_GT(profile.nu, column);
    EXPECT_NEAR(profile.value[column], top, profile.du);
}

// Suction filling: the punch goes down by `travel` while the shoe travels from `from` to `to`,
// at travel / (to − from) × the shoe's speed, from the stroke's start on (also after a restart,
// which starts the stroke through the same DieFill::restore).
TEST(DieFill, ThePunchGoesDownInStepWithTheShoe) {
    Scenario s = dieScenario({{0, 0, 0.002}});
    s.walls.push_back(test::planeWall("punch", {0, 0, -0.002}, {0, 0, 1}));
    s.dieFill.punchWall = "punch";
    s.dieFill.punchTravel = 0.004;
    s.dieFill.punchFrom = 0.002;
    s.dieFill.punchTo = 0.006;
    s.dieFill.shoeSpeed = 0.1;
    Simulation sim(s);
    sim.initialize();
    DieFill fill(s, sim);
    DieFillState stroke;
    stroke.strokeStart = 0.03;
    stroke.phase = static_cast<int>(DieFillPhase::Stroke);
    fill.restore(stroke, sim);
    const WallMotion& punch = sim.walls()[2].motion;
    // The shoe reaches 2 mm at 0.05 s and 6 mm at 0.09 s.
    EXPECT_EQ(punch.at(0.045).pose.translation.z(), 0.0);
    EXPECT_NEAR(punch.at(0.07).pose.translation.z(), -0.002, 1e-12);
    EXPECT_NEAR(punch.at(0.07).velocity.z(), -0.1, 1e-12);
    EXPECT_NEAR(punch.at(0.2).pose.translation.z(), -0.004, 1e-12);
    EXPECT_EQ(punch.at(0.2).velocity.z(), 0.0);
    EXPECT_NEAR(sim.walls()[1].motion.at(0.07).pose.translation.x(), 0.004, 1e-12);  // the shoe
}

TEST(DieFill, APunchThatIsTheShoeOrOutlastsTheStrokeIsRefused) {
    const std::string base = R"([simulation]
time_step = 1e-6
end_time = 0.1
[domain]
min = [-0.03, -0.03, -0.03]
max = [0.03, 0.03, 0.03]
[contact]
normal_stiffness = 1000.0
[[material]]
name = "steel"
density = 7800.0
[[wall]]
name = "table"
plane = { point = [0, 0, 0], normal = [0, 0, 1] }
material = "steel"
[[wall]]
name = "shoe"
plane = { point = [0, 0, 0.02], normal = [0, 0, -1] }
material = "steel"
[[wall]]
name = "punch"
plane = { point = [0, 0, -0.004], normal = [0, 0, 1] }
material = "steel"
[die_fill]
die = "table"
shoe = "shoe"
cavity = { min = [-0.01, -0.01, -0.01], max = [0.01, 0.01, 0.0] }
shoe_inner = { min = [-0.01, -0.01, 0.0], max = [0.01, 0.01, 0.01] }
stroke = 0.05
)";
    auto errorOf = [&](const std::string& punch) {
        try {
            parseScenario(base + punch, "fill.toml");
        } catch (const UsageError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    EXPECT_NE(errorOf("punch = { wall = \"shoe\", travel = 0.008, to = 0.02 }\n")
                  .find("[die_fill] key 'punch.wall': wall 'shoe' is the die or the shoe"),
              std::string::npos)
        << errorOf("punch = { wall = \"shoe\", travel = 0.008, to = 0.02 }\n");
    EXPECT_NE(errorOf("punch = { wall = \"punch\", travel = 0.008, from = 0.01, to = 0.06 }\n")
                  .find("key 'punch.to': 0.06 m is beyond the stroke, 0.05 m"),
              std::string::npos)
        << errorOf("punch = { wall = \"punch\", travel = 0.008, from = 0.01, to = 0.06 }\n");
}

TEST(DieFill, AParticleInsideTheTableBreaksTheMassBalance) {
    Scenario s = dieScenario({{0.0, 0.0, -0.002}, {0.010, 0.010, -0.003}});
    Simulation sim(s);
    sim.initialize();
    DieFill fill(s, sim);
    const MassBalance b = fill.massBalance(sim);
    EXPECT_EQ(b.inDie, 1u);
    EXPECT_EQ(b.elsewhere, 1u);
    EXPECT_FALSE(b.exact());
    EXPECT_EQ(sim.statistics().insideWalls, 1u);
}

/// Bulk density of a lattice of spacing a in z and 4/3 mm in x and y in the shoe:
/// ρ π d³ / (6 a (4/3 mm)²). A lattice's density varies periodically along each axis, so a
/// measuring window is exact only over whole periods: the lattice is placed so that the window
/// (2 d from the shoe's walls and floor, 2 d below the top layer's tops) spans whole periods —
/// 8 mm = 6 × 4/3 mm across, m × a in height.
class LatticeDensity : public ::testing::TestWithParam<double> {};

TEST_P(LatticeDensity, BulkDensityIsTheLatticesPackingFractionTimesDensity) {
    const double a = GetParam(), r = 0.5 * kD;
    const int layers = 6;
    // Window height: (z0 + (layers − 1) a + r − 2d) − 2d = m a with z0 ≥ r.
    double z0 = 0.0;
    for (int m = 1; z0 < r; ++m) z0 = m * a - ((layers - 1) * a + r - 4.0 * kD);
    std::vector<Vec3Spec> lattice;
    for (int k = 0; k < layers; ++k)
        for (int j = 0; j < 9; ++j)
            for (int i = 0; i < 9; ++i)
                lattice.push_back(
                    {-0.006 + (i + 0.5) * 12e-3 / 9, -0.006 + (j + 0.5) * 12e-3 / 9, z0 + k * a});
    Scenario s = dieScenario(lattice);
    Simulation sim(s);
    sim.initialize();
    DieFill fill(s, sim);
    const double expected = 2500.0 * M_PI * kD * kD * kD / (6.0 * a * std::pow(12e-3 / 9, 2));
    EXPECT_NEAR(fill.measureBulkDensity(sim), expected, 0.01 * expected);
}

INSTANTIATE_TEST_SUITE_P(Spacings, LatticeDensity, ::testing::Values(1.0e-3, 1.1e-3, 1.37e-3));

// diefill.h5 says what its parcels stand for; its series survive a read back.
TEST(DieFillRecord, RecordsTheCoarseGrainRatioWithTheSeries) {
    const auto dir = test::freshDirectory("die_fill_record");
    DieFillRecord record;
    record.setCoarseGrain(2.5);
    DieFillSample sample;
    sample.time = 0.125;
    sample.dieMass = 3e-4;
    record.add(sample);
    record.write(dir / "diefill.h5");
    const Hdf5File f = Hdf5File::openReadOnly(dir / "diefill.h5");
    EXPECT_EQ(f.readAttributeDouble("/", "coarse_grain"), 2.5);
    EXPECT_EQ(f.readDoubles("/series/die_mass"), std::vector<double>{3e-4});
    const DieFillRecord back = DieFillRecord::read(dir / "diefill.h5", 1.0);
    ASSERT_EQ(back.samples().size(), 1u);
    EXPECT_EQ(back.samples()[0].time, 0.125);
}

TEST(SphereFractionInBox, MatchesCapVolumesAndIsOneInside) {
    const Vec3 lo(0, 0, 0), hi(1, 1, 1);
    EXPECT_DOUBLE_EQ(sphereFractionInBox(Vec3(0.5, 0.5, 0.5), 0.2, lo, hi), 1.0);
    EXPECT_DOUBLE_EQ(sphereFractionInBox(Vec3(0.5, 0.5, 1.0), 0.2, lo, hi), 0.5);
    EXPECT_DOUBLE_EQ(sphereFractionInBox(Vec3(0.5, 0.5, 2.0), 0.2, lo, hi), 0.0);
    // Only a cap of height h = r/2 is inside: V = π h² (3r − h)/3 = 5π r³/24, of 4/3 π r³: 5/32.
    EXPECT_NEAR(sphereFractionInBox(Vec3(0.5, 0.5, 1.1), 0.2, lo, hi), 5.0 / 32.0, 1e-15);
}

/// The small fill at 0.2 m/s must reach its end on its own with an exact mass balance, some
/// powder in the die, and nothing inside a wall; and it draws its pictures.
TEST(DieFillRun, PoursSettlesStrokesAndEndsWithAnExactMassBalance) {
    const auto dir = test::freshDirectory("die_fill_run");
    const std::string text = smallFillScenario();
    std::ofstream(dir / "fill.toml") << text;
    // A front view of an earlier run in the same folder goes; a file of the user's stays.
    std::filesystem::create_directories(dir / "out" / "images");
    std::ofstream(dir / "out" / "images" / "front_9.999s.png") << "stale";
    std::ofstream(dir / "out" / "images" / "notes.txt") << "mine";
    const auto r = test::runTool(
        "sdfdem", "run " + (dir / "fill.toml").string() + " -q -o " + (dir / "out").string(), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::slurp(dir / "out" / "summary.json"));
    const auto& fill = j["die_fill"];
    EXPECT_EQ(fill["phase"].get<std::string>(), "done");
    EXPECT_TRUE(fill["mass_balance"]["exact"].get<bool>());
    EXPECT_EQ(fill["mass_balance"]["inside_walls"].get<int>(), 0);
    EXPECT_GT(fill["mass_balance"]["in_die"].get<int>(), 20);
    EXPECT_GT(fill["fill_ratio"].get<double>(), 0.1);
    EXPECT_LT(fill["fill_ratio"].get<double>(), 1.2);
    EXPECT_GT(fill["settled_time"].get<double>(), 0.02);
    EXPECT_NEAR(fill["stroke_end"].get<double>() - fill["stroke_start"].get<double>(), 0.12, 1e-12);
    EXPECT_GT(fill["rest_time"].get<double>(), fill["stroke_end"].get<double>());
    EXPECT_LT(j["final"]["max_overlap_over_r"].get<double>(), 0.1);
    for (const char* png : {"fill_ratio.png", "projected_area.png", "fill_map_top.png",
                            "fill_map_cut.png", "floor_load.png", "piv_midstroke.png"})
        EXPECT_TRUE(std::filesystem::exists(dir / "out" / "images" / png)) << png;
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "diefill.h5"));
    // Front views: the settled bed, at 25 % and 75 % of the stroke, its end, and at rest, each
    // named by its time; the stroke's ones at the times the fractions give.
    std::vector<double> viewTimes;
    for (const auto& e : std::filesystem::directory_iterator(dir / "out" / "images")) {
        const std::string name = e.path().filename().string();
        if (name.rfind("front_", 0) == 0) viewTimes.push_back(std::stod(name.substr(6)));
    }
    std::sort(viewTimes.begin(), viewTimes.end());
    ASSERT_EQ(viewTimes.size(), 5u);
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / "images" / "notes.txt"));
    const double start = fill["stroke_start"].get<double>();
    EXPECT_NEAR(viewTimes[1], start + 0.25 * 0.12, 1.5e-3);
    EXPECT_NEAR(viewTimes[2], start + 0.75 * 0.12, 1.5e-3);
    EXPECT_NEAR(viewTimes[3], fill["stroke_end"].get<double>(), 1.5e-3);
    EXPECT_GT(fill["projected_area_mid_stroke_m2"].get<double>(), 0.0);
    // The run's largest overlaps say where they were, per phase and kind of contact; the
    // worst of them is the run's maximum.
    const auto& overlap = j["overlap"];
    EXPECT_DOUBLE_EQ(overlap["worst"]["over_r"].get<double>(),
                     j["final"]["max_overlap_over_r_during_run"].get<double>());
    double largest = 0.0;
    for (const char* phase : {"settle", "stroke", "rest"}) {
        ASSERT_TRUE(overlap["by_phase"].contains(phase)) << phase;
        const auto& pp = overlap["by_phase"][phase]["particle_particle"];
        const auto& pw = overlap["by_phase"][phase]["particle_wall"];
        ASSERT_TRUE(pp.contains("with_particle_id")) << phase;
        EXPECT_EQ(pp["phase"].get<std::string>(), phase);
        if (!pw.is_null()) {
            const std::string wall = pw["with_wall"].get<std::string>();
            EXPECT_TRUE(wall == "table" || wall == "shoe") << wall;
            largest = std::max(largest, pw["over_r"].get<double>());
        }
        largest = std::max(largest, pp["over_r"].get<double>());
    }
    EXPECT_DOUBLE_EQ(largest, overlap["max_over_r"].get<double>());
}

/// The small fill poured by rate into the top 2.5 mm of the shoe instead of placed at once:
/// two batches 0.2 s apart (the region holds about 170 spheres, the total is about 200), so
/// that the first batch has come to rest in the shoe before the second arrives.
std::string pouredFillScenario() {
    std::string text = smallFillScenario();
    const std::string placed =
        "region = { min = [-0.0175, -0.0055, 0.0006], max = [-0.0065, 0.0055, 0.0075] }\n"
        "volume_fraction = 0.25\n";
    const std::size_t at = text.find(placed);
    EXPECT_NE(at, std::string::npos);
    text.replace(at, placed.size(),
                 "pattern = \"stream\"\n"
                 "region = { min = [-0.0175, -0.0055, 0.005], max = [-0.0065, 0.0055, 0.0075] }\n"
                 "mass_rate = 0.02\ntotal_mass = 2.6e-4\nbatch_interval = 0.2\n");
    return text;
}

/// A shoe filled by pouring: all of the mass arrives, and the settling test starts only when
/// the pouring has ended, though the first batch was at rest before the second came.
TEST(DieFillRun, APouredShoeSettlesOnlyAfterThePourEnds) {
    const auto dir = test::freshDirectory("die_fill_poured");
    std::ofstream(dir / "fill.toml") << pouredFillScenario();
    const auto r = test::runTool(
        "sdfdem", "run " + (dir / "fill.toml").string() + " -q -o " + (dir / "out").string(), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::slurp(dir / "out" / "summary.json"));
    const auto& fill = j["die_fill"];
    const double pourEnd = fill["pour_end"].get<double>();
    EXPECT_DOUBLE_EQ(pourEnd, 0.2);                                 // the second batch
    EXPECT_GE(fill["settled_time"].get<double>(), pourEnd + 0.02);  // min_settle_time after it
    EXPECT_EQ(fill["phase"].get<std::string>(), "done");
    EXPECT_TRUE(fill["mass_balance"]["exact"].get<bool>());
    const double sphereMass = 2500.0 * M_PI / 6.0 * 1e-9;  // about: diameters are 1 ± 0.05 mm
    EXPECT_GT(fill["mass_balance"]["inserted"].get<int>(), 0.9 * 2.6e-4 / sphereMass);
    EXPECT_GT(fill["mass_balance"]["in_die"].get<int>(), 20);
}

/// Runs `sdfdem ARGS -q` in `dir`; a non-zero exit fails the test.
void expectSdfdemRuns(const std::filesystem::path& dir, const std::string& args) {
    const auto r = test::runTool("sdfdem", args + " -q", dir);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
}

/// A die fill stopped mid-stroke and restarted ends in the state of the run that was not
/// stopped, bit for bit. The restart must rebuild the neighbour and wall-contact lists with
/// the shoe moving, as the stopped run had them, not at its start pose.
TEST(DieFillRun, ARestartMidStrokeContinuesAsIfItHadNotStopped) {
    const auto dir = test::freshDirectory("die_fill_restart");
    std::ofstream(dir / "fill.toml") << smallFillScenario();
    const std::string fill = (dir / "fill.toml").string();
    const auto summary = [&](const char* out) {
        return nlohmann::json::parse(test::slurp(dir / out / "summary.json"));
    };
    // The stroke of this fill starts at t = 0.0858 s and ends at 0.2058 s.
    expectSdfdemRuns(dir, "run " + fill + " --end-time 0.125 -o " + (dir / "straight").string());
    expectSdfdemRuns(dir, "run " + fill + " --end-time 0.11 -o " + (dir / "stopped").string());
    ASSERT_EQ(summary("stopped")["die_fill"]["phase"].get<std::string>(), "stroke");
    expectSdfdemRuns(
        dir, "run --restart " + (dir / "stopped" / "checkpoint.h5").string() + " --end-time 0.125");
    const auto straight = summary("straight"), restarted = summary("stopped");
    EXPECT_EQ(straight["final"]["time"], restarted["final"]["time"]);
    EXPECT_EQ(straight["final"]["state_sha256"].get<std::string>(),
              restarted["final"]["state_sha256"].get<std::string>());
}

/// One row of sweep.csv: shoe_speed_m_s, fill_ratio, die_mass_kg, wall_clock_s, ok,
/// law_fill_ratio (the fitted law at that speed; NaN without a fit).
struct SweepRow {
    double speed = 0.0, fill = 0.0, law = 0.0;
    bool ok = false;
};

std::vector<SweepRow> readSweepCsv(const std::filesystem::path& path) {
    std::ifstream csv(path);
    std::string line;
    std::getline(csv, line);  // the header
    std::vector<SweepRow> rows;
    while (std::getline(csv, line)) {
        std::vector<std::string> cells;
        std::stringstream in(line);
        for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
        EXPECT_EQ(cells.size(), 6u) << line;
        if (cells.size() != 6) continue;
        rows.push_back(
            {std::stod(cells[0]), std::stod(cells[1]), std::stod(cells[5]), cells[4] == "1"});
    }
    return rows;
}

/// δ(v) = min(1, (v_c / v)^n) fitted to points (v_i, δ_i), ascending in v, by least squares of
/// ln δ — solved exactly, by another route than the program's (a start grid and
/// Levenberg–Marquardt). With the k fastest points above v_c, ln δ = n ln v_c − n ln v is a
/// straight line in ln v: ordinary least squares over those k points gives n and v_c, valid when
/// n > 0 and v_c lies between the k-th fastest speed and the next slower one; the points below
/// v_c add (ln δ)² whatever n and v_c. Where a line's v_c falls outside its gap, the best law
/// with that k has v_c at the gap's end, a data speed: those are tried too (n then in closed
/// form). The smallest sum of squares wins.
struct LawFit {
    double vc = std::nan(""), n = std::nan("");
    double sse = std::numeric_limits<double>::infinity();
};

LawFit leastSquaresLaw(const std::vector<double>& v, const std::vector<double>& fill) {
    const std::size_t m = v.size();
    std::vector<double> x, y;
    for (std::size_t i = 0; i < m; ++i) {
        x.push_back(std::log(v[i]));
        y.push_back(std::log(fill[i]));
    }
    auto sse = [&](double vc, double n) {
        double s = 0.0;
        for (std::size_t i = 0; i < m; ++i) {
            const double r = y[i] + n * std::max(x[i] - std::log(vc), 0.0);
            s += r * r;
        }
        return s;
    };
    LawFit best;
    auto offer = [&](double vc, double n) {
        if (n > 0.0 && sse(vc, n) < best.sse) best = {vc, n, sse(vc, n)};
    };
    for (std::size_t k = 2; k <= m; ++k) {  // the k fastest points above v_c
        const double count = static_cast<double>(k);
        double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
        for (std::size_t i = m - k; i < m; ++i) {
            sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
        }
        const double slope = (count * sxy - sx * sy) / (count * sxx - sx * sx);
        const double n = -slope;
        const double vc = std::exp((sy - slope * sx) / count / n);  // intercept = n ln v_c
        if (vc < v[m - k] && (k == m || vc >= v[m - k - 1])) offer(vc, n);
    }
    for (std::size_t j = 0; j < m; ++j) {  // v_c at a data speed
        double yd = 0.0, dd = 0.0;
        for (std::size_t i = j + 1; i < m; ++i) {
            yd += y[i] * (x[i] - x[j]);
            dd += (x[i] - x[j]) * (x[i] - x[j]);
        }
        if (dd > 0.0) offer(v[j], -yd / dd);
    }
    return best;
}

// A file where the sweep's folder should be is refused before any run starts, with -o and the
// path named (it was "internal error: filesystem error", exit 3).
TEST(DieFillSweep, AFileAsTheOutputFolderIsRefusedBeforeAnyRun) {
    const auto dir = test::freshDirectory("die_fill_sweep_destination");
    std::ofstream(dir / "fill.toml") << smallFillScenario();
    std::ofstream(dir / "results") << "mine";
    const auto r = test::runTool("sdfdem",
                                 "sweep " + (dir / "fill.toml").string() +
                                     " -q --shoe-speed 0.1,0.2 -o " + (dir / "results").string(),
                                 dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("-o " + (dir / "results").string() + ": exists and is a file"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(test::slurp(dir / "results"), "mine");
}

TEST(DieFillSweep, RunsEachSpeedWritesSweepCsvAndPlotAndFits) {
    const auto dir = test::freshDirectory("die_fill_sweep");
    std::ofstream(dir / "fill.toml") << smallFillScenario();
    const auto r = test::runTool("sdfdem",
                                 "sweep " + (dir / "fill.toml").string() +
                                     " -q --shoe-speed 0.4,0.1,0.2 -o " + (dir / "sweep").string(),
                                 dir);
    ASSERT_EQ(r.code, 0) << r.err << r.out;
    const std::vector<SweepRow> rows = readSweepCsv(dir / "sweep" / "sweep.csv");
    std::vector<double> speeds, fills;
    for (const SweepRow& row : rows) {
        EXPECT_TRUE(row.ok) << "the run at " << row.speed << " m/s failed";
        speeds.push_back(row.speed);
        fills.push_back(row.fill);
    }
    ASSERT_EQ(speeds, (std::vector<double>{0.1, 0.2, 0.4}));
    EXPECT_TRUE(std::filesystem::exists(dir / "sweep" / "sweep.png"));
    EXPECT_TRUE(std::filesystem::exists(dir / "sweep" / "v_0.2" / "summary.json"));

    // The fitted law at each speed is the least-squares law of the points, found here
    // independently. δ falls from 0.1 to 0.4 m/s in this die, so there is a fit: the two faster
    // points are above v_c. The tolerance is far above what a sum of squares resolves in double
    // precision (residuals of about √(ε S) ≈ 1e-9) and far below any error of the fit.
    const LawFit expected = leastSquaresLaw(speeds, fills);
    ASSERT_TRUE(std::isfinite(expected.vc))
        << "δ = " << fills[0] << ", " << fills[1] << ", " << fills[2];
    ASSERT_LT(expected.vc, 0.2);
    for (const SweepRow& row : rows) {
        ASSERT_TRUE(std::isfinite(row.law)) << "no fit reported: " << r.out;
        const double law =
            row.speed <= expected.vc ? 1.0 : std::pow(expected.vc / row.speed, expected.n);
        EXPECT_NEAR(row.law, law, 1e-6 * law) << "at " << row.speed << " m/s";
    }
    // v_c and n as the reported law implies them, from its values at the two faster speeds.
    const double n = -std::log(rows[2].law / rows[1].law) / std::log(rows[2].speed / rows[1].speed);
    const double vc = rows[2].speed * std::pow(rows[2].law, 1.0 / n);
    EXPECT_NEAR(n, expected.n, 1e-6 * expected.n);
    EXPECT_NEAR(vc, expected.vc, 1e-6 * expected.vc);
}

}  // namespace
}  // namespace sdfdem
