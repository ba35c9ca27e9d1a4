#include "tests/solver_test_support.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include <unistd.h>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "solver/engine/simulation.h"
#include "tests/test_meshes.h"
#include "tests/tool_run.h"

namespace sdfdem::test {

Scenario baseScenario(double dt, double endTime, double kn) {
    Scenario s;
    s.simulation.name = "test";
    s.simulation.timeStep = dt;
    s.simulation.endTime = endTime;
    s.simulation.whereTimeStep = "test [simulation] time_step";
    s.domain.min = {-0.06, -0.06, -0.03};
    s.domain.max = {0.06, 0.06, 0.08};
    s.domain.where = "test [domain]";
    s.contact.normalStiffness = kn;
    MaterialSpec glass;
    glass.name = "glass";
    glass.density = 2500.0;
    glass.restitution = 0.9;
    glass.friction = 0.3;
    MaterialSpec steel = glass;
    steel.name = "steel";
    steel.density = 7800.0;
    s.materials = {glass, steel};
    return s;
}

Impact collide(Scenario s, double d, double v, bool onPlane) {
    const double gap = 0.02 * d;
    if (onPlane) {
        s.walls = {planeWall("plane", {0, 0, 0}, {0, 0, 1})};
        s.insertions = {listInsertion({{0, 0, 0.5 * d + gap}}, d, {0, 0, -v})};
    } else {
        s.insertions = {listInsertion({{0, 0, -0.5 * d - gap}}, d, {0, 0, 0.5 * v}),
                        listInsertion({{0, 0, 0.5 * d + gap}}, d, {0, 0, -0.5 * v})};
        s.insertions[1].name = "second";
    }
    Simulation sim(s);
    sim.initialize();
    const double dt = s.simulation.timeStep;
    auto gapNow = [&] {
        const auto& x = sim.particles().position;
        return onPlane ? x[0].z() - 0.5 * d : std::abs(x[1].z() - x[0].z()) - d;
    };
    auto normalSpeed = [&] {
        const auto& u = sim.particles().velocity;
        return onPlane ? u[0].z() : std::abs(u[1].z() - u[0].z());
    };
    Impact out;
    double start = -1.0;
    for (int n = 0; n < 1000000; ++n) {
        const bool before = gapNow() < 0.0;
        sim.step();
        const bool now = gapNow() < 0.0;
        if (now) out.largestOverlap = std::max(out.largestOverlap, -gapNow());
        if (!before && now) start = sim.time() - 0.5 * dt;
        if (before && !now) {
            out.contactTime = sim.time() - 0.5 * dt - start;
            out.restitution = normalSpeed() / v;
            break;
        }
    }
    return out;
}

namespace {

std::filesystem::path makeGrid(const std::string& name, const TriangleMesh& mesh,
                               const std::string& flags) {
    static std::mutex mutex;
    static std::map<std::string, std::filesystem::path> made;
    std::lock_guard<std::mutex> lock(mutex);
    if (auto it = made.find(name); it != made.end()) return it->second;
    // One folder per process: ctest -j runs test processes side by side.
    const auto dir = freshDirectory("solver_grid_" + name + "_" + std::to_string(::getpid()));
    writeObj(dir / (name + ".obj"), mesh);
    const auto vdb = dir / (name + ".vdb");
    const ToolRun r = runTool("mesh2sdf",
                              (dir / (name + ".obj")).string() + " -o " + vdb.string() +
                                  " --unit mm --name " + name + " --quiet " + flags,
                              dir);
    EXPECT_EQ(r.code, 0) << r.err;
    made[name] = vdb;
    return vdb;
}

}  // namespace

std::filesystem::path plateGrid() {
    return makeGrid("plate", makeBox({-50, -50, -5}, {50, 50, 0}), "--voxel 0.5mm --band 2mm");
}

std::filesystem::path boxCavityGrid(double side, double voxelMm) {
    TriangleMesh inner = makeBox({0, 0, 0}, {side, side, side});
    flipOrientation(inner);  // the cavity's faces point into it, away from the solid
    return makeGrid(fmt::format("box{}_v{}um", static_cast<int>(side), std::lround(voxelMm * 1e3)),
                    merged(makeBox({-2, -2, -2}, {side + 2, side + 2, side + 2}), inner),
                    fmt::format("--voxel {}mm --band 1.5mm --interior-band 1mm", voxelMm));
}

WallSpec gridWall(const std::string& name, const std::filesystem::path& grid) {
    WallSpec w;
    w.name = name;
    w.kind = WallSpec::Kind::Grid;
    w.gridFile = grid;
    w.material = "steel";
    w.where = "test [[wall]] '" + name + "'";
    w.whereGrid = w.where + " key grid";
    return w;
}

WallSpec planeWall(const std::string& name, const Vec3Spec& point, const Vec3Spec& normal) {
    WallSpec w;
    w.name = name;
    w.kind = WallSpec::Kind::Plane;
    w.planePoint = point;
    w.planeNormal = normal;
    w.material = "steel";
    w.where = "test [[wall]] '" + name + "'";
    return w;
}

InsertionSpec listInsertion(const std::vector<Vec3Spec>& positions, double d,
                            const Vec3Spec& velocity) {
    InsertionSpec ins;
    ins.name = "list";
    ins.material = "glass";
    ins.pattern = InsertionSpec::Pattern::List;
    ins.positions = positions;
    ins.diameter.value = d;
    ins.velocity = velocity;
    ins.regionMin = {-0.01, -0.01, -0.01};
    ins.regionMax = {0.01, 0.01, 0.01};
    ins.where = "test [[insertion]] 'list'";
    return ins;
}

const SmallDie& smallDie() {
    static const SmallDie grids = [] {
        const auto dir = test::freshDirectory("die_fill_grids_" + std::to_string(::getpid()));
        test::writeObj(dir / "die.obj", test::makeBoxDie(30, 15, 6, 4, 3, 4));
        TriangleMesh inner = test::makeBox({-6, -6, -1}, {6, 6, 9});
        flipOrientation(inner);
        // The shoe as outer box minus an inner box that pokes through top and bottom is not a
        // closed solid: build its four walls as boxes instead.
        TriangleMesh walls = test::makeBox({-7, -7, 0.2}, {-6, 7, 8});
        walls = test::merged(walls, test::makeBox({6, -7, 0.2}, {7, 7, 8}));
        walls = test::merged(walls, test::makeBox({-6, -7, 0.2}, {6, -6, 8}));
        walls = test::merged(walls, test::makeBox({-6, 6, 0.2}, {6, 7, 8}));
        test::writeObj(dir / "shoe.obj", walls);
        for (const char* name : {"die", "shoe"}) {
            const auto r =
                test::runTool("mesh2sdf",
                              (dir / (std::string(name) + ".obj")).string() + " -o " +
                                  (dir / (std::string(name) + ".vdb")).string() +
                                  " --unit mm --voxel 0.1mm --band 1mm --quiet --name " + name,
                              dir);
            EXPECT_EQ(r.code, 0) << r.err;
        }
        return SmallDie{dir / "die.vdb", dir / "shoe.vdb"};
    }();
    return grids;
}

std::string smallFillScenario() {
    return R"([simulation]
name = "small_fill"
time_step = 1e-6
end_time = 1.0
seed = 3

[domain]
min = [-0.032, -0.017, -0.007]
max = [0.032, 0.017, 0.02]

[contact]
normal_stiffness = 2000.0

[[material]]
name = "glass"
density = 2500.0
restitution = 0.6
friction = 0.3

[[wall]]
name = "table"
grid = ")" +
           smallDie().die.string() + R"("
material = "glass"

[[wall]]
name = "shoe"
grid = ")" +
           smallDie().shoe.string() + R"("
material = "glass"
position = [-0.012, 0.0, 0.0]

[[insertion]]
material = "glass"
diameter = { distribution = "normal", mean = 1e-3, std = 5e-5, min = 0.9e-3, max = 1.1e-3 }
region = { min = [-0.0175, -0.0055, 0.0006], max = [-0.0065, 0.0055, 0.0075] }
volume_fraction = 0.25

[die_fill]
die = "table"
shoe = "shoe"
cavity = { min = [-0.005, -0.004, -0.0045], max = [0.005, 0.004, 0.0] }
shoe_inner = { min = [-0.006, -0.006, 0.0], max = [0.006, 0.006, 0.008] }
shoe_speed = 0.2
stroke = 0.024
min_settle_time = 0.02
measure_interval = 0.005
front_views = [0.75, 0.25]
)";
}

}  // namespace sdfdem::test
