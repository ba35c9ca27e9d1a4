// sdfdem against LIGGGHTS 3.8 (Debian's `liggghts`), run in the same test: the same cases with
// the same contact models, compared trajectory by trajectory. The LIGGGHTS inputs are the files
// of tests/liggghts/, which a user can run by hand. Both codes take the same IEEE steps for
// these laws, so the paths agree to rounding (at most 6e-18 m apart), far inside the tolerances.
//   Hertz–Mindlin: a sphere thrown along a floor falls, bounces, slides and rolls
//   (hertz_drop_slide.in); its path within 1e-3 of the diameter.
//   Hertz–Mindlin + simplified JKR: four spheres meet and stick as a cluster
//   (sjkr_cluster.in); positions within 1e-3 of the diameter, kinetic energy within 1e-4.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "solver/engine/particles.h"
#include "solver/engine/simulation.h"
#include "tests/solver_test_support.h"
#include "tests/test_meshes.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;
using test::baseScenario;
using test::listInsertion;
using test::planeWall;

constexpr double kD = 1e-3;

/// Runs tests/liggghts/INPUT in `dir` with `-var` arguments; the rows of numbers it printed
/// to `file`. LIGGGHTS is a test dependency (scripts/install-deps installs it): its absence
/// fails the test rather than skipping the comparison.
std::vector<std::vector<double>> runLiggghts(const std::string& input, const std::string& vars,
                                             const fs::path& dir, const std::string& file) {
    const fs::path in = fs::path(SDFDEM_SOURCE_DIR) / "tests" / "liggghts" / input;
    const std::string command =
        fmt::format("cd '{}' && liggghts -in '{}' -log none {} > liggghts.out 2>&1", dir.string(),
                    in.string(), vars);
    const int status = std::system(command.c_str());
    EXPECT_EQ(status, 0) << "LIGGGHTS failed (is Debian's liggghts installed? "
                            "scripts/install-deps installs it); see "
                         << (dir / "liggghts.out").string();
    std::vector<std::vector<double>> rows;
    std::ifstream f(dir / file);
    std::string line;
    while (std::getline(f, line)) {
        std::istringstream s(line);
        std::vector<double> row;
        for (double v; s >> v;) row.push_back(v);
        if (!row.empty()) rows.push_back(row);
    }
    return rows;
}

/// Glass and the floor's steel with the same Hertz properties, as LIGGGHTS' one atom type.
Scenario hertzScenario(double dt, double endTime) {
    Scenario s = baseScenario(dt, endTime, 0.0);
    s.contact.model = ContactModel::Hertz;
    for (MaterialSpec& m : s.materials) {
        m.youngsModulus = 5e7;
        m.poissonRatio = 0.25;
        m.restitution = 0.5;
        m.friction = 0.3;
    }
    return s;
}

TEST(AgainstLiggghts, AHertzSphereThrownAlongAFloorFollowsLiggghtsPath) {
    const fs::path dir = test::freshDirectory("liggghts_drop_slide");
    const int steps = 50000, every = 1000;
    const auto theirs =
        runLiggghts("hertz_drop_slide.in", fmt::format("-var steps {} -var every {}", steps, every),
                    dir, "traj.txt");
    ASSERT_EQ(theirs.size(), static_cast<std::size_t>(steps / every));

    Scenario s = hertzScenario(1e-6, steps * 1e-6);
    s.walls = {planeWall("floor", {0, 0, 0}, {0, 0, 1})};
    s.insertions = {listInsertion({{0.0, 0.0, 0.002}}, kD, {0.2, 0.0, 0.0})};
    Simulation sim(s);
    sim.initialize();
    double worst = 0.0;
    for (const auto& row : theirs) {
        ASSERT_EQ(row.size(), 6u);
        while (sim.stepCount() < static_cast<std::uint64_t>(std::llround(row[0] / 1e-6)))
            sim.step();
        const Vec3 x = sim.particles().position[0];
        const double apart = std::hypot(x.x() - row[1], x.z() - row[2]);
        worst = std::max(worst, apart);
        EXPECT_LT(apart, 1e-3 * kD) << "at t = " << row[0] << " s: sdfdem (" << x.x() << ", "
                                    << x.z() << "), LIGGGHTS (" << row[1] << ", " << row[2] << ")";
    }
    // It really rolls at the end: v = 5/7 of the throw, ω = v/r, in both codes.
    const auto& last = theirs.back();
    EXPECT_NEAR(last[3], 5.0 / 7.0 * 0.2, 2e-3);
    EXPECT_NEAR(sim.particles().angularVelocity[0].y(), last[5], 1e-3 * std::abs(last[5]));
    RecordProperty("largest_distance_m", fmt::format("{:.3g}", worst));
}

/// ½ m v² and ½ I ω² (I = 2/5 m r²) of every particle, as LIGGGHTS' ke and erotate/sphere.
std::pair<double, double> kineticEnergies(const Particles& p) {
    double translational = 0.0, rotational = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        translational += 0.5 * p.mass[k] * p.velocity[k].squaredNorm();
        rotational +=
            0.5 * 0.4 * p.mass[k] * p.radius[k] * p.radius[k] * p.angularVelocity[k].squaredNorm();
    }
    return {translational, rotational};
}

TEST(AgainstLiggghts, FourCohesiveSpheresStickAsLiggghtsClusterDoes) {
    const fs::path dir = test::freshDirectory("liggghts_sjkr_cluster");
    const int steps = 50000, every = 5000;
    const double dt = 1e-7;
    const double ced = 1e6;  // J/m³: strong enough to hold the cluster
    const auto theirs =
        runLiggghts("sjkr_cluster.in",
                    fmt::format("-var steps {} -var every {} -var ced {}", steps, every, ced), dir,
                    "cluster.txt");
    ASSERT_EQ(theirs.size(), static_cast<std::size_t>(steps / every));

    Scenario s = hertzScenario(dt, steps * dt);
    s.simulation.gravity = {0, 0, 0};
    s.contact.cohesion = CohesionModel::Sjkr;
    s.contact.cohesionEnergyDensity = ced;
    // The corners of a tetrahedron of edge 1.001 mm, each moving inwards at 0.02 m/s plus
    // 0.005 m/s sideways (as sjkr_cluster.in).
    const double a = 0.001001 / (2.0 * std::sqrt(2.0)), c = 0.02 / std::sqrt(3.0);
    const double corners[4][3] = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    const double sideways[4][3] = {{0.005, 0, 0}, {-0.005, 0, 0}, {0, 0.005, 0}, {0, -0.005, 0}};
    s.insertions.clear();
    for (int k = 0; k < 4; ++k) {
        const double* q = corners[k];
        const double* t = sideways[k];
        s.insertions.push_back(
            listInsertion({{a * q[0], a * q[1], a * q[2]}}, kD,
                          {-c * q[0] + t[0], -c * q[1] + t[1], -c * q[2] + t[2]}));
        s.insertions.back().name = fmt::format("sphere {}", k + 1);
    }
    Simulation sim(s);
    sim.initialize();
    double worst = 0.0;
    for (const auto& row : theirs) {
        ASSERT_EQ(row.size(), 15u);
        while (sim.stepCount() < static_cast<std::uint64_t>(std::llround(row[0] / dt))) sim.step();
        const Particles& p = sim.particles();
        for (std::size_t k = 0; k < 4; ++k) {
            const std::size_t slot =
                std::find(p.id.begin(), p.id.end(), p.id[0] + k) - p.id.begin();  // in id order
            const Vec3 theirsAt(row[1 + 3 * k], row[2 + 3 * k], row[3 + 3 * k]);
            const double apart = (p.position[slot] - theirsAt).norm();
            worst = std::max(worst, apart);
            EXPECT_LT(apart, 1e-3 * kD) << "sphere " << k + 1 << " at t = " << row[0] << " s";
        }
        const auto [translational, rotational] = kineticEnergies(p);
        EXPECT_NEAR(translational, row[13], 1e-4 * row[13]) << "at t = " << row[0] << " s";
        EXPECT_NEAR(rotational, row[14], 1e-4 * row[14]) << "at t = " << row[0] << " s";
    }
    // They hold together: the last two rows have the same energy (a rigid cluster spinning),
    // far below what they came with.
    const auto& last = theirs.back();
    EXPECT_NEAR(theirs[theirs.size() - 2][13], last[13], 1e-6 * last[13]);
    EXPECT_LT(last[13] + last[14],
              0.05 * 4 * 0.5 * 2500 * M_PI / 6 * 1e-9 * (0.02 * 0.02 + 0.005 * 0.005));
    RecordProperty("largest_distance_m", fmt::format("{:.3g}", worst));
}

}  // namespace
}  // namespace sdfdem
