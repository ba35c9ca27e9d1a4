// The scenario file: every key lands in its field, absent keys take their documented
// defaults, and every kind of mistake is an error naming the file, the line and the key.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include <fmt/format.h>

#include "core/error.h"
#include "solver/scenario/scenario.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;

/// A small valid scenario that the error tests break one line at a time.
const std::string kMinimal = R"([simulation]
time_step = 1e-6
end_time = 0.05

[domain]
min = [-0.01, -0.01, -0.005]
max = [0.01, 0.01, 0.02]

[contact]
normal_stiffness = 1000.0

[[material]]
name = "glass"
density = 2500.0

[[material]]
name = "steel"
density = 7800.0

[[wall]]
name = "floor"
plane = { normal = [0, 0, 1] }
material = "steel"

[[insertion]]
material = "glass"
diameter = 1e-3
pattern = "list"
positions = [[0, 0, 0.005]]
)";

/// The 1-based line of the first line of `text` containing `marker`.
int lineOf(const std::string& text, const std::string& marker) {
    const std::size_t at = text.find(marker);
    EXPECT_NE(at, std::string::npos) << "marker not in text: " << marker;
    if (at == std::string::npos) return -1;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

/// `text` with its one occurrence of `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "not in text: " << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

class ScenarioFile : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               fmt::format("sdfdem_scenario_test_{}_{}", ::getpid(), info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    fs::path write(const fs::path& relative, const std::string& text) const {
        const fs::path path = dir_ / relative;
        fs::create_directories(path.parent_path());
        std::ofstream(path, std::ios::binary) << text;
        return path;
    }

    /// The message of the UsageError that parsing `text` as "<dir>/drop.toml" throws.
    std::string errorOf(const std::string& text) const {
        try {
            parseScenario(text, dir_ / "drop.toml");
        } catch (const UsageError& e) {
            EXPECT_EQ(e.exitCode(), 2);
            EXPECT_FALSE(e.hint().empty());
            return e.what();
        }
        ADD_FAILURE() << "no error for:\n" << text;
        return {};
    }

    /// "<dir>/drop.toml:N:", how messages for `text` start when the fault is on marker's line.
    std::string at(const std::string& text, const std::string& marker) const {
        return fmt::format("{}:{}:", (dir_ / "drop.toml").string(), lineOf(text, marker));
    }

    fs::path dir_;
};

/// EXPECT_CONTAINS(message, part) and EXPECT_STARTS_WITH(message, prefix), printing both on
/// failure (plain gtest: no gmock needed).
::testing::AssertionResult containsFormat(const char*, const char*, const std::string& text,
                                          const std::string& part) {
    if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "expected to contain: " << part << "\n"
                                         << "              actual: " << text;
}
::testing::AssertionResult lacksFormat(const char*, const char*, const std::string& text,
                                       const std::string& part) {
    if (text.find(part) == std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "expected not to contain: " << part << "\n"
                                         << "                  actual: " << text;
}
::testing::AssertionResult startsWithFormat(const char*, const char*, const std::string& text,
                                            const std::string& prefix) {
    if (text.rfind(prefix, 0) == 0) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "expected to start with: " << prefix << "\n"
                                         << "                 actual: " << text;
}
#define EXPECT_CONTAINS(text, part) EXPECT_PRED_FORMAT2(containsFormat, text, part)
#define EXPECT_LACKS(text, part) EXPECT_PRED_FORMAT2(lacksFormat, text, part)
#define EXPECT_STARTS_WITH(text, prefix) EXPECT_PRED_FORMAT2(startsWithFormat, text, prefix)

// ---- valid files ------------------------------------------------------------------------------

const std::string kFull = R"(# every key, none at its default
[simulation]
name = "full run"
time_step = 2e-6
end_time = 0.25
gravity = [0.0, -9.81, 0]
seed = 42
threads = 3
skin = 1.5e-4
reorder_every = 7

[domain]
min = [-0.05, -0.04, -0.01]
max = [0.05, 0.04, 0.1]

[contact]
normal_stiffness = 2000
tangential_stiffness = 500.0
damping = "absolute"
normal_damping = 0.02
tangential_damping = 0.01

[[material]]
name = "glass"
density = 2500.0
restitution = 0.9
friction = 0.3
rolling_friction = 0.01

[[material]]
name = "steel"
density = 7800
restitution = 1
friction = 0
rolling_friction = 0.002

[[pair]]
materials = ["steel", "glass"]
restitution = 0.8
friction = 0.2
rolling_friction = 0.001

[[pair]]
materials = ["glass", "glass"]
friction = 0.4

[[wall]]
name = "die"
grid = "walls/../walls/die.vdb"
grid_name = "die_sdf"
material = "steel"
position = [0.001, 0.002, 0.003]
rotation = { axis = [0, 0, 2], angle = 90 }
[wall.motion]
type = "velocity"
velocity = [0.1, 0, 0]
start = 0.01
stop = 0.5

[[wall]]
name = "floor"
plane = { point = [0, 0, -0.001], normal = [0, 0, 3] }
material = "steel"
motion = { type = "keyframes", times = [0, 0.1, 0.2], positions = [[0,0,0],[0.01,0,0],[0.01,0,0.005]] }

[[wall]]
name = "stirrer"
grid = "stirrer.vdb"
material = "glass"
motion = { type = "rotation", axis = [1, 0, 0], center = [0.0, 0.01, 0.02], angular_velocity = 3.14, start = 0.1 }

[[insertion]]
name = "pour"
material = "glass"
time = 0.001
diameter = { distribution = "normal", mean = 1e-3, std = 5e-5, min = 0.9e-3, max = 1.1e-3 }
pattern = "random"
region = { min = [-0.01, -0.01, 0.05], max = [0.01, 0.01, 0.08] }
avoid_walls = false
count = 1000
velocity = [0, 0, -0.5]
angular_velocity = [1, 2, 3]

[[insertion]]
material = "steel"
diameter = { distribution = "uniform", min = 0.8e-3, max = 1.2e-3 }
pattern = "lattice"
region = { min = [0, 0, 0], max = [0.01, 0.01, 0.01] }
spacing = 1.3e-3

[[insertion]]
material = "glass"
diameter = { distribution = "lognormal", mean = 2e-3, std = 1e-4 }
mass = 0.002
region = { min = [0, 0, 0], max = [0.01, 0.01, 0.01] }

[[insertion]]
material = "glass"
diameter = 2e-3
region = { min = [0, 0, 0], max = [0.01, 0.01, 0.01] }
volume_fraction = 0.3

[[insertion]]
name = "two"
material = "steel"
time = 0.2
diameter = 1e-3
pattern = "list"
positions = [[0, 0, 0.01], [0.002, 0, 0.01]]

[output]
snapshot_interval = 0.01
series_interval = 0.001
checkpoint_interval = 0.05
wall_surfaces = false
)";

/// kFull loaded from a file, with stand-ins for its two grids: each test below checks that one
/// part of it lands in its fields.
class FullScenario : public ScenarioFile {
  protected:
    void SetUp() override {
        ScenarioFile::SetUp();
        write("walls/die.vdb", "stand-in: the parser only checks that the file exists");
        write("stirrer.vdb", "stand-in");
        file_ = write("full.toml", kFull);
        scenario_ = loadScenarioFile(file_);
    }

    /// "<file>:N", N the line of kFull's first line containing `marker`.
    std::string where(const std::string& marker) const {
        return fmt::format("{}:{}", file_.string(), lineOf(kFull, marker));
    }

    fs::path file_;
    Scenario scenario_;
};

TEST_F(FullScenario, KeepsTheFileAndItsText) {
    EXPECT_EQ(scenario_.file, file_);
    EXPECT_EQ(scenario_.text, kFull);
}

TEST_F(FullScenario, SimulationKeys) {
    const Scenario& s = scenario_;
    EXPECT_EQ(s.simulation.name, "full run");
    EXPECT_DOUBLE_EQ(s.simulation.timeStep, 2e-6);
    EXPECT_DOUBLE_EQ(s.simulation.endTime, 0.25);
    EXPECT_EQ(s.simulation.gravity, (Vec3Spec{0.0, -9.81, 0.0}));
    EXPECT_EQ(s.simulation.seed, 42u);
    EXPECT_EQ(s.simulation.threads, 3);
    EXPECT_DOUBLE_EQ(s.simulation.skin, 1.5e-4);
    EXPECT_EQ(s.simulation.reorderEvery, 7);
    EXPECT_EQ(s.simulation.whereTimeStep, where("time_step") + " [simulation] time_step");
}

TEST_F(FullScenario, DomainAndContactKeys) {
    const Scenario& s = scenario_;
    EXPECT_EQ(s.domain.min, (Vec3Spec{-0.05, -0.04, -0.01}));
    EXPECT_EQ(s.domain.max, (Vec3Spec{0.05, 0.04, 0.1}));
    EXPECT_EQ(s.domain.where, where("[domain]") + " [domain]");

    EXPECT_DOUBLE_EQ(s.contact.normalStiffness, 2000.0);  // an integer where a float goes
    EXPECT_DOUBLE_EQ(s.contact.tangentialStiffness, 500.0);
    EXPECT_TRUE(s.contact.absoluteDamping);
    EXPECT_DOUBLE_EQ(s.contact.normalDamping, 0.02);
    EXPECT_DOUBLE_EQ(s.contact.tangentialDamping, 0.01);
    EXPECT_EQ(s.contact.where, where("[contact]") + " [contact]");
}

TEST_F(FullScenario, MaterialsAndPairs) {
    const Scenario& s = scenario_;
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[0].name, "glass");
    EXPECT_DOUBLE_EQ(s.materials[0].density, 2500.0);
    EXPECT_DOUBLE_EQ(s.materials[0].restitution, 0.9);
    EXPECT_DOUBLE_EQ(s.materials[0].friction, 0.3);
    EXPECT_DOUBLE_EQ(s.materials[0].rollingFriction, 0.01);
    EXPECT_EQ(s.materials[0].where, where("[[material]]") + " [[material]] 'glass'");
    EXPECT_EQ(s.materials[1].name, "steel");
    EXPECT_DOUBLE_EQ(s.materials[1].density, 7800.0);
    EXPECT_DOUBLE_EQ(s.materials[1].restitution, 1.0);
    EXPECT_DOUBLE_EQ(s.materials[1].friction, 0.0);
    EXPECT_DOUBLE_EQ(s.materials[1].rollingFriction, 0.002);

    ASSERT_EQ(s.pairs.size(), 2u);
    EXPECT_EQ(s.pairs[0].materialA, "steel");
    EXPECT_EQ(s.pairs[0].materialB, "glass");
    EXPECT_EQ(s.pairs[0].restitution, 0.8);
    EXPECT_EQ(s.pairs[0].friction, 0.2);
    EXPECT_EQ(s.pairs[0].rollingFriction, 0.001);
    EXPECT_EQ(s.pairs[0].where, where("[[pair]]") + " [[pair]] ['steel', 'glass']");
    EXPECT_EQ(s.pairs[1].materialA, "glass");
    EXPECT_EQ(s.pairs[1].materialB, "glass");
    EXPECT_FALSE(s.pairs[1].restitution.has_value());
    EXPECT_EQ(s.pairs[1].friction, 0.4);
    EXPECT_FALSE(s.pairs[1].rollingFriction.has_value());
}

TEST_F(FullScenario, GridWallWithVelocityMotion) {
    const Scenario& s = scenario_;
    const std::string name = file_.string();
    ASSERT_EQ(s.walls.size(), 3u);
    const WallSpec& die = s.walls[0];
    EXPECT_EQ(die.name, "die");
    EXPECT_EQ(die.kind, WallSpec::Kind::Grid);
    EXPECT_TRUE(die.gridFile.is_absolute());
    EXPECT_EQ(die.gridFile, fs::absolute(dir_ / "walls" / "die.vdb").lexically_normal());
    EXPECT_EQ(die.gridName, "die_sdf");
    EXPECT_EQ(die.material, "steel");
    EXPECT_EQ(die.pose.position, (Vec3Spec{0.001, 0.002, 0.003}));
    EXPECT_EQ(die.pose.rotationAxis, (Vec3Spec{0.0, 0.0, 1.0}));  // normalised
    EXPECT_DOUBLE_EQ(die.pose.rotationAngleDeg, 90.0);
    EXPECT_EQ(die.motion.type, MotionSpec::Type::Velocity);
    EXPECT_EQ(die.motion.velocity, (Vec3Spec{0.1, 0.0, 0.0}));
    EXPECT_DOUBLE_EQ(die.motion.start, 0.01);
    EXPECT_DOUBLE_EQ(die.motion.stop, 0.5);
    EXPECT_EQ(die.where,
              fmt::format("{}:{} [[wall]] 'die'", name, lineOf(kFull, "name = \"die\"") - 1));
    EXPECT_EQ(die.whereGrid, where("grid = \"walls") + " [[wall]] 'die' key grid");
    EXPECT_EQ(die.motion.where, where("[wall.motion]") + " [[wall]] 'die' key motion");
}

TEST_F(FullScenario, PlaneWallWithKeyframes) {
    const Scenario& s = scenario_;
    ASSERT_EQ(s.walls.size(), 3u);
    const WallSpec& floor = s.walls[1];
    EXPECT_EQ(floor.kind, WallSpec::Kind::Plane);
    EXPECT_TRUE(floor.gridFile.empty());
    EXPECT_EQ(floor.planePoint, (Vec3Spec{0.0, 0.0, -0.001}));
    EXPECT_EQ(floor.planeNormal, (Vec3Spec{0.0, 0.0, 1.0}));
    EXPECT_EQ(floor.pose.position, (Vec3Spec{0.0, 0.0, 0.0}));
    EXPECT_EQ(floor.pose.rotationAxis, (Vec3Spec{0.0, 0.0, 1.0}));
    EXPECT_EQ(floor.pose.rotationAngleDeg, 0.0);
    EXPECT_EQ(floor.motion.type, MotionSpec::Type::Keyframes);
    EXPECT_EQ(floor.motion.times, (std::vector<double>{0.0, 0.1, 0.2}));
    EXPECT_EQ(floor.motion.positions,
              (std::vector<Vec3Spec>{{0, 0, 0}, {0.01, 0, 0}, {0.01, 0, 0.005}}));
    EXPECT_EQ(floor.motion.where, where("type = \"keyframes\"") + " [[wall]] 'floor' key motion");
}

TEST_F(FullScenario, GridWallWithRotation) {
    const Scenario& s = scenario_;
    ASSERT_EQ(s.walls.size(), 3u);
    const WallSpec& stirrer = s.walls[2];
    EXPECT_EQ(stirrer.gridFile, fs::absolute(dir_ / "stirrer.vdb").lexically_normal());
    EXPECT_TRUE(stirrer.gridName.empty());
    EXPECT_EQ(stirrer.material, "glass");
    EXPECT_EQ(stirrer.motion.type, MotionSpec::Type::Rotation);
    EXPECT_EQ(stirrer.motion.axis, (Vec3Spec{1.0, 0.0, 0.0}));
    EXPECT_EQ(stirrer.motion.center, (Vec3Spec{0.0, 0.01, 0.02}));
    EXPECT_DOUBLE_EQ(stirrer.motion.angularVelocity, 3.14);
    EXPECT_DOUBLE_EQ(stirrer.motion.start, 0.1);
    EXPECT_TRUE(std::isinf(stirrer.motion.stop));
}

TEST_F(FullScenario, RandomInsertionWithNormalDiameters) {
    const Scenario& s = scenario_;
    const std::string name = file_.string();
    ASSERT_EQ(s.insertions.size(), 5u);
    const InsertionSpec& pour = s.insertions[0];
    EXPECT_EQ(pour.name, "pour");
    EXPECT_EQ(pour.material, "glass");
    EXPECT_DOUBLE_EQ(pour.time, 0.001);
    EXPECT_EQ(pour.diameter.distribution, DiameterSpec::Distribution::Normal);
    EXPECT_DOUBLE_EQ(pour.diameter.mean, 1e-3);
    EXPECT_DOUBLE_EQ(pour.diameter.std, 5e-5);
    EXPECT_DOUBLE_EQ(pour.diameter.min, 0.9e-3);
    EXPECT_DOUBLE_EQ(pour.diameter.max, 1.1e-3);
    EXPECT_EQ(pour.diameter.where,
              where("distribution = \"normal\"") + " [[insertion]] 'pour' key diameter");
    EXPECT_EQ(pour.pattern, InsertionSpec::Pattern::Random);
    EXPECT_EQ(pour.regionMin, (Vec3Spec{-0.01, -0.01, 0.05}));
    EXPECT_EQ(pour.regionMax, (Vec3Spec{0.01, 0.01, 0.08}));
    EXPECT_FALSE(pour.avoidWalls);
    EXPECT_EQ(pour.count, 1000u);
    EXPECT_EQ(pour.mass, 0.0);
    EXPECT_EQ(pour.volumeFraction, 0.0);
    EXPECT_EQ(pour.velocity, (Vec3Spec{0.0, 0.0, -0.5}));
    EXPECT_EQ(pour.angularVelocity, (Vec3Spec{1.0, 2.0, 3.0}));
    EXPECT_EQ(pour.where, fmt::format("{}:{} [[insertion]] 'pour'", name,
                                      lineOf(kFull, "name = \"pour\"") - 1));
}

TEST_F(FullScenario, LatticeMassFractionAndListInsertions) {
    const Scenario& s = scenario_;
    ASSERT_EQ(s.insertions.size(), 5u);
    const InsertionSpec& lattice = s.insertions[1];
    EXPECT_EQ(lattice.name, "insertion 2");
    EXPECT_EQ(lattice.diameter.distribution, DiameterSpec::Distribution::Uniform);
    EXPECT_DOUBLE_EQ(lattice.diameter.min, 0.8e-3);
    EXPECT_DOUBLE_EQ(lattice.diameter.max, 1.2e-3);
    EXPECT_EQ(lattice.pattern, InsertionSpec::Pattern::Lattice);
    EXPECT_DOUBLE_EQ(lattice.latticeSpacing, 1.3e-3);
    EXPECT_TRUE(lattice.avoidWalls);
    EXPECT_CONTAINS(lattice.where, "[[insertion]] #2");

    const InsertionSpec& byMass = s.insertions[2];
    EXPECT_EQ(byMass.name, "insertion 3");
    EXPECT_EQ(byMass.diameter.distribution, DiameterSpec::Distribution::LogNormal);
    EXPECT_DOUBLE_EQ(byMass.diameter.mean, 2e-3);
    EXPECT_EQ(byMass.diameter.min, 0.0);
    EXPECT_EQ(byMass.diameter.max, 0.0);
    EXPECT_EQ(byMass.pattern, InsertionSpec::Pattern::Random);  // the default pattern
    EXPECT_EQ(byMass.count, 0u);
    EXPECT_DOUBLE_EQ(byMass.mass, 0.002);

    const InsertionSpec& byFraction = s.insertions[3];
    EXPECT_EQ(byFraction.diameter.distribution, DiameterSpec::Distribution::Fixed);
    EXPECT_DOUBLE_EQ(byFraction.diameter.value, 2e-3);
    EXPECT_DOUBLE_EQ(byFraction.volumeFraction, 0.3);

    const InsertionSpec& list = s.insertions[4];
    EXPECT_EQ(list.pattern, InsertionSpec::Pattern::List);
    EXPECT_DOUBLE_EQ(list.time, 0.2);
    EXPECT_EQ(list.positions, (std::vector<Vec3Spec>{{0, 0, 0.01}, {0.002, 0, 0.01}}));
}

TEST_F(FullScenario, OutputKeys) {
    const Scenario& s = scenario_;
    EXPECT_DOUBLE_EQ(s.output.snapshotInterval, 0.01);
    EXPECT_DOUBLE_EQ(s.output.seriesInterval, 0.001);
    EXPECT_DOUBLE_EQ(s.output.checkpointInterval, 0.05);
    EXPECT_FALSE(s.output.wallSurfaces);
}

TEST_F(ScenarioFile, AbsentKeysTakeTheirDefaults) {
    const Scenario s = parseScenario(kMinimal, dir_ / "little_drop.toml");
    EXPECT_EQ(s.simulation.name, "little_drop");  // the file's stem
    EXPECT_EQ(s.simulation.gravity, (Vec3Spec{0.0, 0.0, -9.81}));
    EXPECT_EQ(s.simulation.seed, 1u);
    EXPECT_EQ(s.simulation.threads, 0);
    EXPECT_EQ(s.simulation.skin, -1.0);
    EXPECT_EQ(s.simulation.reorderEvery, 20);
    EXPECT_EQ(s.contact.tangentialStiffness, -1.0);
    EXPECT_FALSE(s.contact.absoluteDamping);
    EXPECT_EQ(s.contact.normalDamping, 0.0);
    EXPECT_EQ(s.contact.tangentialDamping, 0.0);
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.materials[0].restitution, 0.5);
    EXPECT_EQ(s.materials[0].friction, 0.5);
    EXPECT_EQ(s.materials[0].rollingFriction, 0.0);
    EXPECT_TRUE(s.pairs.empty());
    ASSERT_EQ(s.walls.size(), 1u);
    EXPECT_EQ(s.walls[0].planePoint, (Vec3Spec{0.0, 0.0, 0.0}));
    EXPECT_EQ(s.walls[0].motion.type, MotionSpec::Type::Fixed);
    EXPECT_FALSE(s.walls[0].motion.where.empty());
    EXPECT_TRUE(s.walls[0].whereGrid.empty());
    ASSERT_EQ(s.insertions.size(), 1u);
    EXPECT_EQ(s.insertions[0].name, "insertion 1");
    EXPECT_EQ(s.insertions[0].time, 0.0);
    EXPECT_EQ(s.insertions[0].velocity, (Vec3Spec{0.0, 0.0, 0.0}));
    EXPECT_EQ(s.output.snapshotInterval, 0.0);
    EXPECT_EQ(s.output.seriesInterval, 0.0);
    EXPECT_EQ(s.output.checkpointInterval, 0.0);
    EXPECT_TRUE(s.output.wallSurfaces);
    EXPECT_EQ(s.output.wallSurfaceAdaptivity, 0.1);
    EXPECT_EQ(s.output.snapshotCompression, OutputSpec::Compression::Auto);
}

// [output]'s drawing and storage keys: read when valid, refused with the key and the range.
TEST_F(ScenarioFile, OutputCompressionAndWallAdaptivity) {
    const std::string text =
        kMinimal + "\n[output]\nsnapshot_compression = \"on\"\nwall_surface_adaptivity = 0.5\n";
    const Scenario s = parseScenario(text, dir_ / "drop.toml");
    EXPECT_EQ(s.output.snapshotCompression, OutputSpec::Compression::On);
    EXPECT_DOUBLE_EQ(s.output.wallSurfaceAdaptivity, 0.5);
    const Scenario off = parseScenario(replaced(text, "\"on\"", "\"off\""), dir_ / "drop.toml");
    EXPECT_EQ(off.output.snapshotCompression, OutputSpec::Compression::Off);

    const std::string bad = replaced(text, "\"on\"", "\"gzip\"");
    EXPECT_CONTAINS(errorOf(bad), at(bad, "snapshot_compression") +
                                      " [output] key 'snapshot_compression': must be \"auto\", "
                                      "\"on\" or \"off\", got \"gzip\"");
    const std::string over = replaced(text, "= 0.5", "= 1.5");
    EXPECT_CONTAINS(errorOf(over), at(over, "wall_surface_adaptivity") +
                                       " [output] key 'wall_surface_adaptivity': is 1.5; "
                                       "volumeToMesh's adaptivity runs from 0 to 1");
    EXPECT_CONTAINS(errorOf(replaced(text, "= 0.5", "= -0.1")),
                    "key 'wall_surface_adaptivity': must be >= 0");
}

TEST_F(ScenarioFile, TangentialDampingDefaultsToNormalDamping) {
    const Scenario s = parseScenario(
        replaced(kMinimal, "normal_stiffness = 1000.0",
                 "normal_stiffness = 1000.0\ndamping = \"absolute\"\nnormal_damping = 0.03"),
        dir_ / "drop.toml");
    EXPECT_TRUE(s.contact.absoluteDamping);
    EXPECT_DOUBLE_EQ(s.contact.normalDamping, 0.03);
    EXPECT_DOUBLE_EQ(s.contact.tangentialDamping, 0.03);
}

TEST_F(ScenarioFile, ValidationDropParses) {
    const Scenario s =
        loadScenarioFile(fs::path(SDFDEM_SOURCE_DIR) / "scenarios" / "validation_drop.toml");
    EXPECT_DOUBLE_EQ(s.simulation.timeStep, 1e-6);
    EXPECT_DOUBLE_EQ(s.simulation.endTime, 0.05);
    EXPECT_EQ(s.domain.min, (Vec3Spec{-0.01, -0.01, -0.005}));
    EXPECT_EQ(s.domain.max, (Vec3Spec{0.01, 0.01, 0.02}));
    EXPECT_DOUBLE_EQ(s.contact.normalStiffness, 1000.0);
    ASSERT_EQ(s.walls.size(), 1u);
    EXPECT_EQ(s.walls[0].kind, WallSpec::Kind::Plane);
    EXPECT_EQ(s.walls[0].material, "steel");
    ASSERT_EQ(s.insertions.size(), 1u);
    EXPECT_EQ(s.insertions[0].pattern, InsertionSpec::Pattern::List);
    EXPECT_EQ(s.insertions[0].positions, (std::vector<Vec3Spec>{{0.0, 0.0, 0.005}}));
    EXPECT_DOUBLE_EQ(s.insertions[0].diameter.value, 1e-3);
    EXPECT_EQ(s.materials.at(0).name, "glass");
    EXPECT_DOUBLE_EQ(s.materials.at(0).restitution, 0.9);
    EXPECT_DOUBLE_EQ(s.materials.at(1).density, 7800.0);
    EXPECT_DOUBLE_EQ(s.output.snapshotInterval, 0.001);
}

TEST_F(ScenarioFile, DocumentedExampleParses) {
    // The last ```toml block of docs/scenario.md, with stand-ins for its grid files.
    std::ifstream in(fs::path(SDFDEM_SOURCE_DIR) / "docs" / "scenario.md");
    ASSERT_TRUE(in) << "docs/scenario.md";
    const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t begin = doc.rfind("```toml\n");
    ASSERT_NE(begin, std::string::npos);
    const std::size_t end = doc.find("```", begin + 8);
    ASSERT_NE(end, std::string::npos);
    const std::string example = doc.substr(begin + 8, end - begin - 8);
    for (const char* grid : {"die.vdb", "shoe.vdb", "stirrer.vdb"}) write(grid, "stand-in");
    const Scenario s = parseScenario(example, dir_ / "fill.toml");
    EXPECT_EQ(s.walls.size(), 5u);
    EXPECT_EQ(s.insertions.size(), 3u);
    EXPECT_EQ(s.pairs.size(), 1u);
}

TEST_F(ScenarioFile, MessagesUseTheFileNameAsWritten) {
    try {
        parseScenario(replaced(kMinimal, "density = 2500.0", "density = -1"),
                      "scenarios/drop.toml");
        FAIL() << "no error";
    } catch (const UsageError& e) {
        EXPECT_STARTS_WITH(e.what(), "scenarios/drop.toml:14: ");
    }
}

// ---- errors -----------------------------------------------------------------------------------

TEST_F(ScenarioFile, UnknownKeySuggestsTheNearest) {
    const std::string text = replaced(kMinimal, "material = \"steel\"\n",
                                      "material = \"steel\"\n[wall.motion]\ntype = "
                                      "\"velocity\"\nvelocty = [0.1, 0, 0]\n");
    const std::string e = errorOf(text);
    EXPECT_STARTS_WITH(e, at(text, "velocty"));
    EXPECT_CONTAINS(e,
                    "[[wall]] 'floor' key 'motion.velocty': unknown key; did you mean "
                    "'motion.velocity'?");

    const std::string t2 = replaced(kMinimal, "time_step", "time_stpe");
    EXPECT_CONTAINS(errorOf(t2), at(t2, "time_stpe") +
                                     " [simulation] key 'time_stpe': unknown key; did you "
                                     "mean 'time_step'?");
}

TEST_F(ScenarioFile, UnknownKeyFarFromAnyHasNoSuggestion) {
    const std::string text =
        replaced(kMinimal, "density = 2500.0", "density = 2500.0\nflavour = 1");
    const std::string e = errorOf(text);
    EXPECT_CONTAINS(e, at(text, "flavour") + " [[material]] 'glass' key 'flavour': unknown key");
    EXPECT_LACKS(e, "did you mean");
}

TEST_F(ScenarioFile, UnknownSectionSuggestsTheNearest) {
    const std::string text = replaced(kMinimal, "[contact]", "[contcat]");
    EXPECT_CONTAINS(errorOf(text),
                    at(text, "[contcat]") + " unknown section [contcat]; did you mean [contact]?");
    const std::string t2 = replaced(kMinimal, "[[wall]]", "[[walls]]");
    EXPECT_CONTAINS(errorOf(t2), "did you mean [[wall]]?");
    const std::string t3 = replaced(kMinimal, "[[wall]]", "[wall]");
    EXPECT_CONTAINS(errorOf(t3), "write [[wall]]");
}

TEST_F(ScenarioFile, WrongTypeNamesWhatWasGiven) {
    const std::string text = replaced(kMinimal, "time_step = 1e-6", "time_step = \"1e-6s\"");
    EXPECT_CONTAINS(errorOf(text), at(text, "time_step") +
                                       " [simulation] key 'time_step': expected a number, got a "
                                       "string (\"1e-6s\")");
    // A float where an integer goes is not rounded quietly.
    const std::string t2 = replaced(kMinimal, "end_time = 0.05", "end_time = 0.05\nseed = 1.5");
    EXPECT_CONTAINS(errorOf(t2),
                    "key 'seed': expected an integer, got a floating-point "
                    "number (1.5)");
    // An [x, y, z] with two entries.
    const std::string t3 =
        replaced(kMinimal, "end_time = 0.05", "end_time = 0.05\ngravity = [0, -9.81]");
    EXPECT_CONTAINS(errorOf(t3), at(t3, "gravity") +
                                     " [simulation] key 'gravity': expected "
                                     "an array of 3 numbers");
    const std::string t4 = replaced(kMinimal, "[0, 0, 0.005]", "[0, \"0\", 0.005]");
    EXPECT_CONTAINS(errorOf(t4), "key 'positions[0][1]': expected a number, got a string");
    const std::string t5 = replaced(kMinimal, "positions", "avoid_walls = 1\npositions");
    EXPECT_CONTAINS(errorOf(t5), "key 'avoid_walls': ");
}

TEST_F(ScenarioFile, MissingRequiredKeyNamesTheSectionLine) {
    const std::string text = replaced(kMinimal, "density = 2500.0\n", "");
    EXPECT_CONTAINS(
        errorOf(text),
        at(text, "[[material]]") + " [[material]] 'glass' key 'density': required key is missing");
    const std::string t2 = replaced(kMinimal, "normal_stiffness = 1000.0\n", "");
    EXPECT_CONTAINS(errorOf(t2), at(t2, "[contact]") +
                                     " [contact] key 'normal_stiffness': required key is "
                                     "missing");
    const std::string t3 = replaced(kMinimal, "material = \"glass\"\n", "");
    EXPECT_CONTAINS(errorOf(t3),
                    at(t3, "[[insertion]]") + " [[insertion]] #1 key 'material': required key");
}

TEST_F(ScenarioFile, MissingSectionIsAnError) {
    const std::string text = replaced(kMinimal,
                                      "[domain]\nmin = [-0.01, -0.01, -0.005]\nmax = "
                                      "[0.01, 0.01, 0.02]\n",
                                      "");
    EXPECT_CONTAINS(errorOf(text), "missing required section [domain]");
    const std::string noMaterial =
        "[simulation]\ntime_step = 1e-6\nend_time = 1\n[domain]\n"
        "min = [0, 0, 0]\nmax = [1, 1, 1]\n[contact]\n"
        "normal_stiffness = 1\n";
    EXPECT_CONTAINS(errorOf(noMaterial), "[[material]]");
}

TEST_F(ScenarioFile, NegativeDensityIsOutOfRange) {
    const std::string text = replaced(kMinimal, "density = 2500.0", "density = -2500");
    EXPECT_CONTAINS(errorOf(text),
                    at(text, "density = -2500") +
                        " [[material]] 'glass' key 'density': must be a density from 1 "
                        "to 100000 kg/m³, got -2500");
    // Scales no material has, at which the masses and contact times of the run under- or
    // overflow and its state turns to NaN.
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "density = 2500.0", "density = 1e-300")),
                    "key 'density': must be a density from 1 to 100000 kg/m³, got 1e-300");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "density = 2500.0", "density = 2e5")),
                    "key 'density': must be a density from 1 to 100000 kg/m³, got 200000");
}

/// kMinimal with a shoe wall and a [die_fill] section ending in `extra`.
std::string withDieFill(const std::string& extra) {
    return kMinimal + R"(
[[wall]]
name = "shoe"
plane = { normal = [1, 0, 0] }
material = "steel"

[die_fill]
die = "floor"
shoe = "shoe"
cavity = { min = [-0.005, -0.005, -0.004], max = [0.005, 0.005, 0.0] }
shoe_inner = { min = [-0.006, -0.006, 0.0], max = [0.006, 0.006, 0.008] }
stroke = 0.02
)" + extra;
}

TEST_F(ScenarioFile, DieFillFrontViewsDefaultToMidStrokeAndAreSorted) {
    EXPECT_EQ(parseScenario(withDieFill(""), dir_ / "f.toml").dieFill.frontViews,
              std::vector<double>{0.5});
    EXPECT_EQ(parseScenario(withDieFill("front_views = [0.9, 0.1, 0.5]\n"), dir_ / "f.toml")
                  .dieFill.frontViews,
              (std::vector<double>{0.1, 0.5, 0.9}));
}

TEST_F(ScenarioFile, DieFillFrontViewsMustBeFractionsOfTheStroke) {
    const std::string text = withDieFill("front_views = [0.5, 1.2]\n");
    EXPECT_CONTAINS(errorOf(text), at(text, "front_views") +
                                       " [die_fill] key 'front_views': element 1 is 1.2; it must "
                                       "be a fraction of the stroke between 0 and 1");
}

TEST_F(ScenarioFile, RestitutionMustBeInZeroToOne) {
    for (const std::string bad : {"0", "0.0", "1.5", "-0.2"}) {
        const std::string text =
            replaced(kMinimal, "density = 2500.0", "density = 2500.0\nrestitution = " + bad);
        EXPECT_CONTAINS(errorOf(text), at(text, "restitution") +
                                           " [[material]] 'glass' key 'restitution': must be "
                                           "in (0, 1]");
    }
    const Scenario s =
        parseScenario(replaced(kMinimal, "density = 2500.0", "density = 2500.0\nrestitution = 1"),
                      dir_ / "drop.toml");
    EXPECT_EQ(s.materials[0].restitution, 1.0);
    const std::string pair = kMinimal +
                             "\n[[pair]]\nmaterials = [\"glass\", \"steel\"]\n"
                             "restitution = 0\n";
    EXPECT_CONTAINS(errorOf(pair),
                    "[[pair]] ['glass', 'steel'] key 'restitution': must be "
                    "in (0, 1]");
}

TEST_F(ScenarioFile, UndefinedMaterialListsTheDefinedOnes) {
    const std::string text = replaced(kMinimal, "material = \"steel\"", "material = \"iron\"");
    EXPECT_CONTAINS(errorOf(text), at(text, "\"iron\"") +
                                       " [[wall]] 'floor' key 'material': undefined material "
                                       "'iron'; defined materials: 'glass' and 'steel'");
    const std::string t2 = replaced(kMinimal, "material = \"glass\"", "material = \"glas\"");
    EXPECT_CONTAINS(errorOf(t2),
                    "[[insertion]] #1 key 'material': undefined material "
                    "'glas' (did you mean 'glass'?); defined materials: "
                    "'glass' and 'steel'");
    const std::string t3 = kMinimal + "[[pair]]\nmaterials = [\"glass\", \"brass\"]\n";
    EXPECT_CONTAINS(errorOf(t3), "key 'materials[1]': undefined material 'brass'");
}

TEST_F(ScenarioFile, MissingGridFileNamesTheResolvedPath) {
    const std::string text =
        replaced(kMinimal, "plane = { normal = [0, 0, 1] }", "grid = \"grids/plate.vdb\"");
    const std::string e = errorOf(text);
    EXPECT_CONTAINS(e, at(text, "grid =") + " [[wall]] 'floor' key 'grid': no such file: ");
    EXPECT_CONTAINS(e, fs::absolute(dir_ / "grids" / "plate.vdb").lexically_normal().string());
    // The same file, once it exists, is found relative to the scenario's folder.
    write("grids/plate.vdb", "stand-in");
    const Scenario s = parseScenario(text, dir_ / "drop.toml");
    EXPECT_EQ(s.walls[0].gridFile, fs::absolute(dir_ / "grids" / "plate.vdb").lexically_normal());
    EXPECT_EQ(s.walls[0].whereGrid,
              fmt::format("{}:{} [[wall]] 'floor' key grid", (dir_ / "drop.toml").string(),
                          lineOf(text, "grid =")));
}

TEST_F(ScenarioFile, GridAndPlaneExcludeEachOther) {
    write("plate.vdb", "stand-in");
    const std::string text = replaced(kMinimal, "plane = { normal = [0, 0, 1] }",
                                      "grid = \"plate.vdb\"\nplane = { normal = [0, 0, 1] }");
    EXPECT_CONTAINS(errorOf(text), at(text, "plane =") +
                                       " [[wall]] 'floor' key 'plane': 'grid' and 'plane' "
                                       "exclude each other");
    const std::string neither = replaced(kMinimal, "plane = { normal = [0, 0, 1] }\n", "");
    EXPECT_CONTAINS(errorOf(neither), "exactly one of 'grid'");
    const std::string zero = replaced(kMinimal, "[0, 0, 1]", "[0, 0, 0]");
    EXPECT_CONTAINS(errorOf(zero), "key 'plane.normal': must be a non-zero vector");
}

TEST_F(ScenarioFile, KeyframesNeedOnePositionPerTime) {
    const std::string text = replaced(
        kMinimal, "material = \"steel\"\n",
        "material = \"steel\"\n[wall.motion]\ntype = \"keyframes\"\ntimes = [0, 0.1, 0.2]\n"
        "positions = [[0, 0, 0], [0.01, 0, 0]]\n");
    EXPECT_CONTAINS(errorOf(text), at(text, "positions = [[0, 0, 0], [0.01") +
                                       " [[wall]] 'floor' key 'motion.positions': has 2 "
                                       "entries but 'times' has 3");
    const std::string t2 = replaced(text, "[0, 0.1, 0.2]", "[0, 0.1, 0.1]");
    EXPECT_CONTAINS(errorOf(t2), "key 'motion.times': must be strictly increasing");
    const std::string t3 = replaced(text, "[0, 0.1, 0.2]", "[0]");
    EXPECT_CONTAINS(errorOf(t3), "key 'motion.times': needs at least 2 times");
}

TEST_F(ScenarioFile, KeyOfAnotherMotionTypeIsAnError) {
    const std::string text =
        replaced(kMinimal, "material = \"steel\"\n",
                 "material = \"steel\"\nmotion = { type = \"velocity\", velocity = [0, 0, 1], "
                 "times = [0, 1] }\n");
    EXPECT_CONTAINS(errorOf(text), at(text, "motion =") +
                                       " [[wall]] 'floor' key 'motion.times': this key is for "
                                       "type = \"keyframes\", but type = \"velocity\"");
    const std::string t2 = replaced(text, "times = [0, 1]", "stop = 1");
    const std::string t3 =
        replaced(t2, "type = \"velocity\", velocity = [0, 0, 1]", "type = \"fixed\"");
    EXPECT_CONTAINS(errorOf(t3),
                    "key 'motion.stop': this key is for type = \"velocity\" "
                    "or \"rotation\"");
    const std::string t4 = replaced(text, "type = \"velocity\"", "type = \"keyframe\"");
    EXPECT_CONTAINS(errorOf(t4),
                    "key 'motion.type': must be \"fixed\", \"velocity\", "
                    "\"keyframes\" or \"rotation\", got \"keyframe\"; did you "
                    "mean \"keyframes\"?");
    const std::string t5 = replaced(t2, "stop = 1", "start = 2, stop = 1");
    EXPECT_CONTAINS(errorOf(t5), "key 'motion.stop': must be > start (2), got 1");
}

TEST_F(ScenarioFile, RandomInsertionTakesExactlyOneAmount) {
    const std::string random = replaced(kMinimal, "pattern = \"list\"\npositions = [[0, 0, 0.005]]",
                                        "pattern = \"random\"\nregion = { min = [0, 0, 0], max = "
                                        "[0.01, 0.01, 0.01] }\ncount = 10\nmass = 0.001");
    EXPECT_CONTAINS(errorOf(random), at(random, "mass =") +
                                         " [[insertion]] #1 key 'mass': give exactly one of "
                                         "'count', 'mass' or 'volume_fraction', but 'count' "
                                         "is also given");
    const std::string none = replaced(random, "count = 10\nmass = 0.001", "");
    EXPECT_CONTAINS(errorOf(none), "exactly one of 'count', 'mass'");
    const std::string dense = replaced(random, "count = 10\nmass = 0.001", "volume_fraction = 0.8");
    EXPECT_CONTAINS(errorOf(dense), "key 'volume_fraction': must be in (0, 0.74), got 0.8");
    const std::string listKey = replaced(random, "mass = 0.001", "positions = [[0, 0, 0]]");
    EXPECT_CONTAINS(errorOf(listKey),
                    "key 'positions': this key is for pattern = \"list\", "
                    "but pattern = \"random\"");
    const std::string noRegion =
        replaced(random, "region = { min = [0, 0, 0], max = [0.01, 0.01, 0.01] }\n", "");
    EXPECT_CONTAINS(errorOf(noRegion), "key 'region': required key is missing");
    const std::string badRegion =
        replaced(random, "max = [0.01, 0.01, 0.01]", "max = [0.01, 0, 0.01]");
    EXPECT_CONTAINS(errorOf(badRegion), "key 'region.max': must be > min in every axis, but y");
}

TEST_F(ScenarioFile, StreamTakesOneRateAndAnEnd) {
    const std::string stream = replaced(
        kMinimal, "pattern = \"list\"\npositions = [[0, 0, 0.005]]",
        "time = 0.01\npattern = \"stream\"\nregion = { min = [0, 0, 0], max = [0.01, 0.01, "
        "0.01] }\nmass_rate = 0.05\ntotal_mass = 0.002\nvelocity = [0, 0, -0.1]");
    const Scenario sc = parseScenario(stream, dir_ / "drop.toml");
    const InsertionSpec& in = sc.insertions.at(0);
    EXPECT_EQ(in.pattern, InsertionSpec::Pattern::Stream);
    EXPECT_EQ(in.massRate, 0.05);
    EXPECT_EQ(in.totalMass, 0.002);
    EXPECT_EQ(in.stop, 0.0);
    EXPECT_EQ(in.time, 0.01);
    EXPECT_EQ(in.batchInterval, 0.0);

    const std::string both = replaced(stream, "mass_rate = 0.05", "mass_rate = 0.05\nrate = 100");
    EXPECT_CONTAINS(errorOf(both), at(both, "rate = 100") +
                                       " [[insertion]] #1 key 'rate': give exactly one of "
                                       "'mass_rate' (kg/s) and 'rate' (particles/s)");
    const std::string noRate = replaced(stream, "mass_rate = 0.05\n", "");
    EXPECT_CONTAINS(errorOf(noRate), "key 'mass_rate': required key is missing");
    const std::string endless = replaced(stream, "total_mass = 0.002\n", "");
    EXPECT_CONTAINS(errorOf(endless), "key 'total_mass': required key is missing");
    EXPECT_CONTAINS(errorOf(endless), "a stream needs an end");
    const std::string early = replaced(stream, "total_mass = 0.002", "stop = 0.005");
    EXPECT_CONTAINS(errorOf(early), at(early, "stop =") +
                                        " [[insertion]] #1 key 'stop': must be after the "
                                        "stream's start (time = 0.01 s), got 0.005");
    const std::string negative = replaced(stream, "mass_rate = 0.05", "mass_rate = -1");
    EXPECT_CONTAINS(errorOf(negative), "key 'mass_rate': must be > 0, got -1");
    const std::string randomKey = replaced(stream, "total_mass = 0.002", "stop = 1\ncount = 3");
    EXPECT_CONTAINS(errorOf(randomKey),
                    "key 'count': this key is for pattern = \"random\", "
                    "but pattern = \"stream\"");
    const std::string streamKey = replaced(stream, "pattern = \"stream\"", "pattern = \"random\"");
    EXPECT_CONTAINS(errorOf(streamKey), "key 'mass_rate': this key is for pattern = \"stream\"");
}

TEST_F(ScenarioFile, LatticeSpacingMustHoldTheLargestParticle) {
    const std::string text = replaced(kMinimal, "pattern = \"list\"\npositions = [[0, 0, 0.005]]",
                                      "pattern = \"lattice\"\nregion = { min = [0, 0, 0], max = "
                                      "[0.01, 0.01, 0.01] }\nspacing = 0.9e-3");
    EXPECT_CONTAINS(errorOf(text), "key 'spacing': must be >= the largest diameter (0.001 m)");
}

TEST_F(ScenarioFile, DiameterDistributionsAreChecked) {
    const std::string uniform = replaced(kMinimal, "diameter = 1e-3",
                                         "diameter = { distribution = \"uniform\", min = 2e-3, "
                                         "max = 1e-3 }");
    EXPECT_CONTAINS(errorOf(uniform), "key 'diameter.max': must be > min (0.002), got 0.001");
    const std::string mean = replaced(uniform, "min = 2e-3, max = 1e-3", "mean = 1e-3");
    EXPECT_CONTAINS(errorOf(mean),
                    "key 'diameter.mean': this key is for distribution = "
                    "\"normal\" or \"lognormal\"");
    const std::string noStd = replaced(kMinimal, "diameter = 1e-3",
                                       "diameter = { distribution = \"normal\", mean = 1e-3 }");
    EXPECT_CONTAINS(errorOf(noStd), "key 'diameter.std': required key is missing");
    const std::string zero = replaced(kMinimal, "diameter = 1e-3", "diameter = 0");
    const std::string range = "must be a particle diameter from 1e-7 m (0.1 µm) to 10 m, got ";
    EXPECT_CONTAINS(errorOf(zero), "key 'diameter': " + range + "0");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "diameter = 1e-3", "diameter = 1e-300")),
                    "key 'diameter': " + range + "1e-300");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "diameter = 1e-3", "diameter = 50")),
                    "key 'diameter': " + range + "50");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "diameter = 1e-3",
                                     "diameter = { distribution = \"normal\", mean = 1e-9, "
                                     "std = 0 }")),
                    "key 'diameter.mean': " + range + "1e-9");
    const std::string text = replaced(kMinimal, "diameter = 1e-3", "diameter = \"1mm\"");
    EXPECT_CONTAINS(errorOf(text), "key 'diameter': expected a number (m) or a table");
}

TEST_F(ScenarioFile, DampingKeysNeedAbsoluteDamping) {
    const std::string text = replaced(kMinimal, "normal_stiffness = 1000.0",
                                      "normal_stiffness = 1000.0\nnormal_damping = 0.1");
    EXPECT_CONTAINS(errorOf(text), at(text, "normal_damping") +
                                       " [contact] key 'normal_damping': this key is for "
                                       "damping = \"absolute\", but damping = \"restitution\" "
                                       "(the default)");
    const std::string absolute = replaced(kMinimal, "normal_stiffness = 1000.0",
                                          "normal_stiffness = 1000.0\ndamping = \"absolute\"");
    EXPECT_CONTAINS(errorOf(absolute),
                    "[contact] key 'normal_damping': required key is "
                    "missing (damping = \"absolute\")");
}

/// kMinimal with the Hertz law: glass and steel with their moduli.
std::string hertzText() {
    std::string text = replaced(kMinimal, "normal_stiffness = 1000.0", "model = \"hertz\"");
    text = replaced(text, "density = 2500.0", "density = 2500.0\nyoungs_modulus = 5e7");
    return replaced(text, "density = 7800.0",
                    "density = 7800.0\nyoungs_modulus = 2e11\npoisson_ratio = 0.3");
}

TEST_F(ScenarioFile, HertzCohesionAndLimitForceKeysLandInTheirFields) {
    std::string text = replaced(hertzText(), "model = \"hertz\"",
                                "model = \"hertz\"\nimpact_speed = 1.5\ncohesion = \"sjkr\"\n"
                                "cohesion_energy_density = 3e5\nlimit_force = true");
    text = replaced(text, "material = \"steel\"", "material = \"steel\"\nlimit_force = true");
    text +=
        "\n[[pair]]\nmaterials = [\"glass\", \"steel\"]\nmodel = \"linear\"\n"
        "cohesion = \"none\"\nlimit_force = false\n";
    text = replaced(text, "model = \"hertz\"", "model = \"hertz\"\nnormal_stiffness = 800");
    const Scenario s = parseScenario(text, dir_ / "drop.toml");
    EXPECT_EQ(s.contact.model, ContactModel::Hertz);
    EXPECT_EQ(s.contact.impactSpeed, 1.5);
    EXPECT_EQ(s.contact.cohesion, CohesionModel::Sjkr);
    EXPECT_EQ(s.contact.cohesionEnergyDensity, 3e5);
    EXPECT_TRUE(s.contact.limitForce);
    EXPECT_EQ(s.contact.normalStiffness, 800.0);
    EXPECT_EQ(s.materials[0].youngsModulus, 5e7);
    EXPECT_EQ(s.materials[0].poissonRatio, 0.25);  // the default
    EXPECT_EQ(s.materials[1].poissonRatio, 0.3);
    EXPECT_TRUE(s.walls[0].limitForce);
    ASSERT_EQ(s.pairs.size(), 1u);
    EXPECT_EQ(s.pairs[0].model, ContactModel::Linear);
    EXPECT_EQ(s.pairs[0].cohesion, CohesionModel::None);
    EXPECT_EQ(s.pairs[0].limitForce, false);
    // The linear default needs no new key and keeps its defaults.
    const Scenario linear = parseScenario(kMinimal, dir_ / "drop.toml");
    EXPECT_EQ(linear.contact.model, ContactModel::Linear);
    EXPECT_EQ(linear.contact.cohesion, CohesionModel::None);
    EXPECT_FALSE(linear.contact.limitForce);
    EXPECT_FALSE(linear.walls[0].limitForce);
}

TEST_F(ScenarioFile, HertzMaterialInputsAreChecked) {
    for (const std::string bad : {"0", "-5e7"}) {
        const std::string text =
            replaced(hertzText(), "youngs_modulus = 5e7", "youngs_modulus = " + bad);
        EXPECT_CONTAINS(errorOf(text),
                        at(text, "youngs_modulus = " + bad) +
                            " [[material]] 'glass' key 'youngs_modulus': must be > 0");
    }
    for (const std::string bad : {"0.6", "-1", "-1.5"}) {
        const std::string text =
            replaced(hertzText(), "poisson_ratio = 0.3", "poisson_ratio = " + bad);
        EXPECT_CONTAINS(errorOf(text), at(text, "poisson_ratio") +
                                           " [[material]] 'steel' key 'poisson_ratio': must be in "
                                           "(-1, 0.5]");
    }
    const std::string absolute =
        replaced(hertzText(), "model = \"hertz\"", "model = \"hertz\"\ndamping = \"absolute\"");
    EXPECT_CONTAINS(errorOf(absolute), at(absolute, "damping") +
                                           " [contact] key 'damping': the Hertz law takes its "
                                           "damping from the restitution");
    const std::string speed = replaced(kMinimal, "normal_stiffness = 1000.0",
                                       "normal_stiffness = 1000.0\nimpact_speed = 2");
    EXPECT_CONTAINS(errorOf(speed), at(speed, "impact_speed") +
                                        " [contact] key 'impact_speed': this key is for model = "
                                        "\"hertz\", but model = \"linear\" (the default)");
    const std::string typo = replaced(kMinimal, "normal_stiffness = 1000.0",
                                      "normal_stiffness = 1000.0\nmodel = \"herz\"");
    EXPECT_CONTAINS(errorOf(typo), "did you mean \"hertz\"?");
}

TEST_F(ScenarioFile, JkrNeedsTheHertzLawAndAWorkOfAdhesion) {
    const std::string linear = replaced(kMinimal, "normal_stiffness = 1000.0",
                                        "normal_stiffness = 1000.0\ncohesion = \"jkr\"\n"
                                        "work_of_adhesion = 0.1");
    EXPECT_CONTAINS(errorOf(linear), at(linear, "cohesion") +
                                         " [contact] key 'cohesion': JKR adhesion acts on Hertz "
                                         "contacts: it needs model = \"hertz\"");
    const std::string stray = replaced(kMinimal, "normal_stiffness = 1000.0",
                                       "normal_stiffness = 1000.0\nwork_of_adhesion = 0.1");
    EXPECT_CONTAINS(errorOf(stray), at(stray, "work_of_adhesion") +
                                        " [contact] key 'work_of_adhesion': this key is for "
                                        "cohesion = \"jkr\", but cohesion = \"none\" (the "
                                        "default)");
    const std::string pair = kMinimal +
                             "\n[[pair]]\nmaterials = [\"glass\", \"steel\"]\ncohesion = "
                             "\"sjkr\"\nwork_of_adhesion = 0.1\n";
    EXPECT_CONTAINS(errorOf(pair), at(pair, "work_of_adhesion") +
                                       " [[pair]] ['glass', 'steel'] key 'work_of_adhesion': "
                                       "this pair has cohesion = \"sjkr\"");
}

TEST_F(ScenarioFile, CohesionKeysNeedACohesionModel) {
    const std::string without =
        replaced(kMinimal, "normal_stiffness = 1000.0",
                 "normal_stiffness = 1000.0\ncohesion_energy_density = 1e5");
    EXPECT_CONTAINS(errorOf(without), at(without, "cohesion_energy_density") +
                                          " [contact] key 'cohesion_energy_density': this key is "
                                          "for cohesion = \"sjkr\", but cohesion = \"none\" (the "
                                          "default)");
    const std::string missing = replaced(kMinimal, "normal_stiffness = 1000.0",
                                         "normal_stiffness = 1000.0\ncohesion = \"sjkr\"");
    EXPECT_CONTAINS(errorOf(missing),
                    "[contact] key 'cohesion_energy_density': required key is "
                    "missing (cohesion = \"sjkr\")");
    const std::string pair = kMinimal +
                             "\n[[pair]]\nmaterials = [\"glass\", \"steel\"]\ncohesion = "
                             "\"none\"\ncohesion_energy_density = 1e5\n";
    EXPECT_CONTAINS(errorOf(pair),
                    at(pair, "cohesion_energy_density") +
                        " [[pair]] ['glass', 'steel'] key 'cohesion_energy_density': "
                        "this pair has cohesion = \"none\"");
    const std::string undefined =
        kMinimal + "\n[[pair]]\nmaterials = [\"glass\", \"iron\"]\nmodel = \"hertz\"\n";
    EXPECT_CONTAINS(errorOf(undefined),
                    "[[pair]] ['glass', 'iron'] key 'materials[1]': undefined "
                    "material 'iron'; defined materials: 'glass' and 'steel'");
}

TEST_F(ScenarioFile, NamesMustBeUnique) {
    const std::string text = kMinimal + "[[material]]\nname = \"glass\"\ndensity = 1\n";
    EXPECT_CONTAINS(errorOf(text),
                    fmt::format("duplicate material name 'glass' (first defined at line {})",
                                lineOf(kMinimal, "name = \"glass\"")));
    const std::string walls = kMinimal +
                              "[[wall]]\nname = \"floor\"\nplane = { normal = [0, 0, "
                              "1] }\nmaterial = \"steel\"\n";
    EXPECT_CONTAINS(errorOf(walls), "duplicate wall name 'floor'");
    const std::string pairs = kMinimal +
                              "[[pair]]\nmaterials = [\"glass\", \"steel\"]\n"
                              "[[pair]]\nmaterials = [\"steel\", \"glass\"]\n";
    EXPECT_CONTAINS(errorOf(pairs), "is already given at line");
}

TEST_F(ScenarioFile, DomainMaxMustExceedMin) {
    const std::string text =
        replaced(kMinimal, "max = [0.01, 0.01, 0.02]", "max = [0.01, 0.01, -0.01]");
    EXPECT_CONTAINS(errorOf(text), at(text, "max = [0.01, 0.01, -0.01]") +
                                       " [domain] key 'max': must be > min in every axis, but "
                                       "z: max = -0.01 <= min = -0.005");
}

TEST_F(ScenarioFile, TomlSyntaxErrorNamesTheLine) {
    const std::string text = replaced(kMinimal, "density = 7800.0", "density = = 7800.0");
    const std::string e = errorOf(text);
    EXPECT_STARTS_WITH(e, at(text, "density = = 7800.0") + " TOML syntax error");
}

TEST_F(ScenarioFile, LoadReportsAMissingFile) {
    try {
        loadScenarioFile(dir_ / "nowhere.toml");
        FAIL() << "no error";
    } catch (const UsageError& e) {
        EXPECT_CONTAINS(e.what(), "nowhere.toml: no such file");
    }
}

TEST_F(ScenarioFile, LoadKeepsTheVerbatimText) {
    const std::string text = "# a comment the checkpoint must keep\r\n" + kMinimal;
    const fs::path file = write("verbatim.toml", text);
    const Scenario s = loadScenarioFile(file);
    EXPECT_EQ(s.text, text);
    EXPECT_EQ(s.file, file);
    EXPECT_EQ(s.simulation.name, "verbatim");
}

}  // namespace
}  // namespace sdfdem
