// A DEM scenario as plain data: what `sdfdem run scenario.toml` simulates.
//
// scenario_file.cpp fills it from TOML (docs/scenario.md documents every key); tests build it
// directly. Every value is in SI units. `where` strings name the file, line and key a value
// came from, so errors found later (a grid too coarse, a time step too large) still point the
// user at the line to change.
//
// Example:
//   Scenario s = loadScenarioFile("scenarios/validation_drop.toml");
//   // solver/engine/simulation.h: the walls are loaded, the time step checked
//   Simulation sim(s, [](const std::string& warning) { std::cerr << warning << "\n"; });
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace sdfdem {

using Vec3Spec = std::array<double, 3>;

struct SimulationSpec {
    std::string name;       ///< default: the scenario file's stem
    double timeStep = 0.0;  ///< s
    double endTime = 0.0;   ///< s
    Vec3Spec gravity = {0.0, 0.0, -9.81};
    std::uint64_t seed = 1;
    int threads = 0;            ///< 0: every core
    double skin = -1.0;         ///< m; < 0: 0.1 × largest particle diameter
    int reorderEvery = 20;      ///< neighbour rebuilds between k-d tree reorderings
    std::string whereTimeStep;  ///< "file:line [simulation] time_step"
};

/// Particles whose centre leaves this box are removed and reported.
struct DomainSpec {
    Vec3Spec min{}, max{};
    std::string where;
};

/// The normal law of a pair (contact_law.h).
enum class ContactModel { Linear, Hertz };
/// Cohesion of a pair: none, simplified JKR (F = k_c × contact area), or JKR (work of adhesion
/// W; the contact survives past δ = 0 until pull-off).
enum class CohesionModel { None, Sjkr, Jkr };

struct ContactSpec {
    ContactModel model = ContactModel::Linear;  ///< every pair's, unless its [[pair]] says
    double normalStiffness = 0.0;               ///< k_n, N/m (linear pairs; 0: not given)
    double tangentialStiffness = -1.0;          ///< k_t, N/m; < 0: 2/7 k_n
    /// false: η_n from each pair's restitution; true: the absolute values below (N s/m)
    bool absoluteDamping = false;
    double normalDamping = 0.0;      ///< η_n, N s/m, absolute damping only
    double tangentialDamping = 0.0;  ///< η_t, N s/m, absolute damping only
    CohesionModel cohesion = CohesionModel::None;
    double cohesionEnergyDensity = 0.0;  ///< k_c, J/m³ (simplified JKR)
    double workOfAdhesion = 0.0;         ///< W, J/m² (JKR)
    bool limitForce = false;             ///< F_n clipped at zero for every pair
    /// m/s: the impact speed of the Hertz time-step check; < 0: the solver derives one
    /// (time_step_check.h)
    double impactSpeed = -1.0;
    std::string where;
    std::string whereModel;  ///< "file:line [contact] key model" (the section when absent)
};

struct MaterialSpec {
    std::string name;
    double density = 0.0;          ///< kg/m³
    double restitution = 0.5;      ///< e in (0, 1]
    double friction = 0.5;         ///< μ ≥ 0
    double rollingFriction = 0.0;  ///< μ_r ≥ 0 (dimensionless, torque = μ_r R* |F_n|)
    std::string where;
    /// λ ≥ 1: each particle of this material is a parcel standing for λ³ particles of the
    /// powder (diameter λ d, mass λ³ m; docs/coarse_grain.md). 1: the powder itself.
    double coarseGrain = 1.0;
    std::string whereCoarseGrain;  ///< "file:line [[material]] 'iron' key coarse_grain"
    double youngsModulus = 0.0;    ///< Y, Pa (Hertz pairs; 0: not given)
    double poissonRatio = 0.25;    ///< ν in (−1, 0.5] (Hertz pairs)
};

/// Contact overrides for one pair of materials (particle–particle or particle–wall).
struct PairSpec {
    std::string materialA, materialB;
    std::optional<double> restitution, friction, rollingFriction;
    std::optional<ContactModel> model;
    std::optional<CohesionModel> cohesion;
    std::optional<double> cohesionEnergyDensity;  ///< J/m³
    std::optional<double> workOfAdhesion;         ///< J/m²
    std::optional<bool> limitForce;
    std::string where;
};

/// A rigid pose: x_world = R x_wall + position, R from an axis and an angle.
struct PoseSpec {
    Vec3Spec position{};
    Vec3Spec rotationAxis = {0.0, 0.0, 1.0};
    double rotationAngleDeg = 0.0;
};

/// Prescribed wall motion, relative to the initial pose.
struct MotionSpec {
    enum class Type { Fixed, Velocity, Keyframes, Rotation };
    Type type = Type::Fixed;
    // Velocity: translation at `velocity` (m/s) during [start, stop].
    Vec3Spec velocity{};
    double start = 0.0;
    double stop = std::numeric_limits<double>::infinity();
    // Keyframes: position offsets (m) at times (s), linear in between, held outside.
    std::vector<double> times;
    std::vector<Vec3Spec> positions;
    // Rotation about the axis through `center` (world) at `angularVelocity` (rad/s) during
    // [start, stop], right-handed.
    Vec3Spec axis = {0.0, 0.0, 1.0};
    Vec3Spec center{};
    double angularVelocity = 0.0;
    std::string where;
};

struct WallSpec {
    enum class Kind { Grid, Plane };
    std::string name;
    Kind kind = Kind::Grid;
    std::filesystem::path gridFile;          ///< absolute (resolved against the scenario's folder)
    std::string gridName;                    ///< empty: the file's only grid
    Vec3Spec planePoint{};                   ///< Plane: a point on it, wall frame
    Vec3Spec planeNormal = {0.0, 0.0, 1.0};  ///< Plane: into free space, wall frame
    std::string material;
    bool limitForce = false;  ///< its contacts' F_n clipped at zero (a receding gate or punch)
    PoseSpec pose;
    MotionSpec motion;
    std::string where;      ///< "file:line [[wall]] 'name'"
    std::string whereGrid;  ///< "file:line [[wall]] 'name' key grid"
};

/// Particle diameters: fixed, or drawn from a distribution truncated to [min, max].
struct DiameterSpec {
    enum class Distribution { Fixed, Uniform, Normal, LogNormal };
    Distribution distribution = Distribution::Fixed;
    double value = 0.0;            ///< Fixed
    double mean = 0.0, std = 0.0;  ///< Normal, LogNormal: of the diameter itself (m)
    double min = 0.0, max = 0.0;   ///< Uniform bounds; truncation for the others (0: none)
    std::string where;
};

struct InsertionSpec {
    enum class Pattern { Random, Lattice, List, Stream };
    std::string name;  ///< default "insertion N"
    std::string material;
    double time = 0.0;  ///< s, when the particles appear
    /// The diameters of the particles the solver simulates: for a coarse-grained material the
    /// parcels', λ × `originalDiameter` (parseScenario fills both; a scenario built in code
    /// sets `diameter` and may leave `originalDiameter` empty).
    DiameterSpec diameter;
    std::optional<DiameterSpec> originalDiameter;  ///< the powder's, as the file gives them
    Pattern pattern = Pattern::Random;
    Vec3Spec regionMin{}, regionMax{};  ///< Random, Lattice: the box
    bool avoidWalls = true;             ///< only where φ > r for every wall
    // Random: exactly one of these three (> 0).
    std::uint64_t count = 0;
    double mass = 0.0;                ///< kg
    double volumeFraction = 0.0;      ///< of the region's volume
    double latticeSpacing = 0.0;      ///< Lattice: simple cubic, first point spacing/2 in
    std::vector<Vec3Spec> positions;  ///< List
    // Stream: batches into the region from `time` on, at exactly one of two rates, until
    // `stop` or `totalMass` (at least one is given).
    double massRate = 0.0;       ///< kg/s
    double particleRate = 0.0;   ///< particles/s
    double stop = 0.0;           ///< s; 0: none (then totalMass > 0)
    double totalMass = 0.0;      ///< kg; 0: none (then stop > 0)
    double batchInterval = 0.0;  ///< s between batches; 0: the fall time through the region
    Vec3Spec velocity{};
    Vec3Spec angularVelocity{};
    std::string where;
};

struct OutputSpec {
    double snapshotInterval = 0.0;    ///< s; 0: first and last state only
    double seriesInterval = 0.0;      ///< s; 0: every 100 steps
    double checkpointInterval = 0.0;  ///< s; 0: at the end only
    bool wallSurfaces = true;         ///< extract wall iso-surfaces for ParaView
    /// volumeToMesh adaptivity of the drawn grid walls: 0 one vertex per surface voxel, up to
    /// 1 fewer, larger triangles where the wall is flat (drawing only; the physics keeps the
    /// grid). 0.1 draws the gear die's table with 26 times fewer vertices than 0, as faithfully.
    double wallSurfaceAdaptivity = 0.1;
    bool contacts = false;  ///< a contact dataset (pairs, forces, overlaps) per snapshot
    /// Chunked, compressed snapshot datasets: Auto above 10^5 rows, or always / never.
    enum class Compression { Auto, On, Off } snapshotCompression = Compression::Auto;
};

/// The die-filling job (docs/diefill.md): pour into the shoe, settle, move the shoe across the
/// die, stop, wait until the die's powder is at rest; measure as it goes.
struct DieFillSpec {
    bool enabled = false;
    std::string dieWall;                      ///< the [[wall]] holding the cavity
    std::string shoeWall;                     ///< the [[wall]] of the shoe; this section moves it
    Vec3Spec cavityMin{}, cavityMax{};        ///< a box around the cavity; its top is the table top
    Vec3Spec shoeInnerMin{}, shoeInnerMax{};  ///< the shoe's interior, in the shoe's frame
    double shoeSpeed = 0.1;                   ///< m/s along +x
    double stroke = 0.0;                      ///< m the shoe travels
    double settledKineticEnergy = 1e-3;       ///< settled when KE/N < this × m̄ g d̄
    double restKineticEnergy = 1e-3;          ///< the die at rest when its KE/N < this × m̄ g d̄
    double minSettleTime = 0.02;              ///< s after the pouring ends before the settling test
    double measureInterval = 0.01;            ///< s
    /// Front views during the stroke, at these fractions of it (0 < f < 1), as the frames a
    /// high-speed camera would keep; the settled state, the stroke's end and the end are
    /// always drawn.
    std::vector<double> frontViews{0.5};
    /// Suction filling: a lower punch (a wall) drawn down by `punchTravel` while the shoe
    /// travels from `punchFrom` to `punchTo` (m of the stroke), like a cam on a rotary press:
    /// its speed is punchTravel / (punchTo − punchFrom) × shoeSpeed. Empty: no punch.
    std::string punchWall;
    double punchTravel = 0.0, punchFrom = 0.0, punchTo = 0.0;  ///< m
    std::string where;
};

struct Scenario {
    std::filesystem::path file;  ///< the scenario file (empty when built in code)
    std::string text;            ///< its full text (embedded in checkpoints)
    SimulationSpec simulation;
    DomainSpec domain;
    ContactSpec contact;
    std::vector<MaterialSpec> materials;
    std::vector<PairSpec> pairs;
    std::vector<WallSpec> walls;
    std::vector<InsertionSpec> insertions;
    OutputSpec output;
    DieFillSpec dieFill;
};

/// Reads and checks a scenario file. Throws UsageError naming file, line and key for unknown
/// keys (with the nearest valid key), wrong types, missing required keys, out-of-range values
/// and references to undefined materials. Paths are resolved against the file's folder.
Scenario loadScenarioFile(const std::filesystem::path& file);

/// The same from text; `file` is used for messages and to resolve relative paths.
Scenario parseScenario(const std::string& text, const std::filesystem::path& file);

}  // namespace sdfdem
