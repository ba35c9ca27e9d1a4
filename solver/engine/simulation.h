// One DEM run in memory: particles, walls, neighbour lists, and the time step that advances
// them. The run loop (run_job.h) owns outputs, progress and checkpoints; this class owns the
// physics and nothing else.
//
// Time integration is velocity Verlet, the scheme LIGGGHTS' nve/sphere uses, chosen because it
// is second order, symplectic for conservative forces (energy does not drift when e = 1, μ = 0)
// and needs one force evaluation per step:
//   v ← v + ½Δt F/m,  ω ← ω + ½Δt T/I,  x ← x + Δt v,  F, T ← forces(x, v),  v ← v + ½Δt F/m, …
// Velocity-dependent forces (dashpots, friction) see the half-step velocity, as in LIGGGHTS.
//
// Example:
//   Simulation sim(scenario);
//   sim.initialize();
//   while (sim.time() < scenario.simulation.endTime) sim.step();
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "core/error.h"
#include "solver/engine/block_exchange.h"
#include "solver/engine/block_scheduler.h"
#include "solver/engine/contact_record.h"
#include "solver/engine/contact_table.h"
#include "solver/engine/halo_exchange.h"
#include "solver/engine/neighbor_list.h"
#include "solver/engine/particles.h"
#include "solver/engine/rank_balance.h"
#include "solver/engine/rank_group.h"
#include "solver/engine/stream_insertion.h"
#include "solver/engine/wall.h"
#include "solver/engine/wall_contact_list.h"
#include "solver/scenario/scenario.h"

namespace sdfdem {

struct LostParticle {
    std::uint64_t id;
    double time;
    Vec3 position;
};

/// The contact with the largest overlap of one kind: δ / r (r the smaller radius of a pair)
/// and who touches. `slot` is kNoSlot when there was no such contact.
struct OverlapExtreme {
    static constexpr std::uint32_t kNoSlot = ~0u;
    double ratio = 0.0;
    std::uint32_t slot = kNoSlot;   ///< particle i
    std::uint32_t other = kNoSlot;  ///< particle j of a pair, or the wall's index
    /// Keeps the larger; on a tie the earlier (lower block) one, so the result is the same
    /// for any thread count.
    void offer(double r, std::uint32_t i, std::uint32_t o) {
        if (r > ratio) *this = {r, i, o};
    }
};

/// Figures of the last force evaluation.
/// What the particles do to one wall at the last force evaluation: the sum of their contact
/// forces on it and the torque of those forces (and of the rolling torques) about the wall
/// frame's origin (its `position`, moving with it).
struct WallLoad {
    Vec3 force = Vec3::Zero();   ///< N
    Vec3 torque = Vec3::Zero();  ///< N m
};

struct StepStatistics {
    std::uint64_t pairContacts = 0;
    std::uint64_t wallContacts = 0;
    double maxOverlapRatio = 0.0;     ///< max δ / r over all contacts
    std::uint64_t insideWalls = 0;    ///< particles whose centre is inside a wall (φ < 0)
    OverlapExtreme maxPairOverlap;    ///< other = particle j's slot
    OverlapExtreme maxWallOverlap;    ///< other = the wall's index
    std::vector<WallLoad> wallLoads;  ///< per wall, in [[wall]] order
};

/// The state stopped being finite: after a step a particle's position is NaN or infinite. An
/// InputError (exit 1): the scenario's physics is unstable (a time step too large for its
/// contacts), not the program at fault. Thrown by step(); the state is not usable after it.
class NonFiniteState : public InputError {
  public:
    using InputError::InputError;
};

/// Everything a restart needs to continue bit-identically (checkpoint.h writes it).
struct SimulationState {
    double time = 0.0;
    std::uint64_t step = 0;
    std::uint64_t nextId = 0;
    std::uint64_t rebuilds = 0;
    double rebuildTime = 0.0;  ///< when the neighbour lists were last built
    Particles particles;
    std::vector<Vec3> referencePositions;  ///< positions at the last rebuild (slot order)
    std::vector<PairHistory> pairHistory;
    std::vector<WallHistory> wallHistory;
    std::vector<char> insertionDone;
    std::vector<StreamState> streams;  ///< per insertion; used by pattern = "stream"
    std::vector<LostParticle> lost;
};

/// What a block's kick-and-drift pass found (Simulation::kickAndDrift): its largest move since
/// the last rebuild, and whether a particle left the domain. Reduced over blocks by max and
/// "or", which are exact in any order.
struct BlockDrift {
    double maxDisplacement2 = 0.0;  ///< largest |x − reference|² (0 without reference)
    bool anyOutside = false;        ///< a particle left the domain or stopped being finite
};

class Simulation {
  public:
    /// Loads the walls, checks the time step and the insertions. Throws UsageError naming the
    /// scenario's file/line/key on anything unusable. `warn` receives warnings (may be empty).
    /// `ranks`: the processes the run is shared between (rank_group.h); every rank must make
    /// the same calls in the same order, as each step() and shareState() is a collective.
    explicit Simulation(const Scenario& scenario, std::function<void(const std::string&)> warn = {},
                        const RankGroup& ranks = singleProcess());
    ~Simulation();

    /// Inserts the particles due at t = 0, builds the lists and evaluates the first forces.
    void initialize();
    /// Continues from a checkpointed state instead of initialize().
    void restore(const SimulationState& state);

    void step();

    /// Collective: gives every rank every block's particles (positions, velocities at the end
    /// of the step, forces) and contacts (springs, touching flags, recorded forces) as the
    /// last step left them; between two calls each rank advances only its own blocks'. Call it
    /// on every rank before particles(), state(), stateHash(), contacts(), contactState() or
    /// wallContactLoads(), which refuse otherwise; a no-op in one process and when nothing
    /// changed since the last call.
    void shareState();
    const RankGroup& ranks() const { return *ranks_; }
    /// How evenly the force pass was shared between the ranks, over the force evaluations since
    /// this process started: a rank's load is its blocks' weight (particles, pair and wall
    /// contact candidates, rankShares) over its measured speed (rank_balance.h; until measured,
    /// the same for all), and the imbalance of an evaluation is the largest load over the mean
    /// (1: even; P: one rank did it all). 1 in one process.
    /// And the ghosts: a rank's are the other ranks' particles its force pass reads (the far
    /// ends of the cross pairs its blocks own), whose state their ranks send it after every
    /// drift (halo_exchange.h); the mean over the ranks and evaluations, and the largest of any
    /// rank (0 in one process).
    struct RankLoad {
        double meanImbalance = 1.0, maxImbalance = 1.0;
        double meanGhosts = 0.0, maxGhosts = 0.0;
        /// The halo's bytes a rank receives a step (halo_exchange.h), mean over the ranks.
        double meanHaloBytes = 0.0;
        /// The busy times measured (rank_balance.h): the largest rank's over the mean, at the
        /// comparisons; how many comparisons judged, and how many cuts between rebuilds they
        /// called for.
        double meanBusyImbalance = 1.0, maxBusyImbalance = 1.0;
        std::uint64_t balanceComparisons = 0, cutsBySpeed = 0;
    };
    RankLoad rankLoad() const;
    /// How the ranks compare their speeds and cut again (rank_balance.h); the defaults unless
    /// a test asks for other. No effect on the results, which do not depend on the cut.
    void setRankBalance(const RankBalanceOptions& options) { balance_.setOptions(options); }
    /// Every rank's blocks in the current cut (the same on every rank; one range in one
    /// process).
    const std::vector<BlockRange>& blockShares() const { return rankShares_; }
    /// How often shareState() gathered every rank's particles to every rank (0 in one process).
    std::uint64_t stateGathers() const { return stateGathers_; }

    /// Asks the ranks to stop: the next step() carries the wish in the agreement every step
    /// makes anyway (one MPI_Allreduce), and after it stopAgreed() is true on every rank if
    /// any rank asked, so all stop after the same step without a collective of their own.
    void askToStop(bool wish) { stopWished_ = wish; }
    /// Whether some rank asked to stop before the last step() (in one process: this one).
    bool stopAgreed() const { return stopAgreed_; }

    double time() const { return time_; }
    std::uint64_t stepCount() const { return step_; }
    double timeStep() const { return dt_; }
    double contactTime() const { return contactTime_; }
    double skin() const { return skin_; }
    std::uint64_t rebuildCount() const { return rebuilds_; }
    /// The particles at the end of the last step (velocities at full step). On ranks, after
    /// shareState().
    const Particles& particles() const {
        if (!particlesShared_) requireSharedState("particles");
        finishKick();
        return particles_;
    }
    /// How many particles there are (on every rank, shared or not).
    std::size_t particleCount() const { return particles_.size(); }
    /// The id of the particle in `slot` (on every rank, shared or not).
    std::uint64_t particleId(std::uint32_t slot) const { return particles_.id[slot]; }
    /// One particle at the end of the last step, without the pass over all particles that
    /// particles() may make to complete their velocities (for reporting one contact). On ranks
    /// whose state is not shared, a collective: the particle's rank gives it to all.
    struct ParticleAt {
        std::uint64_t id = 0;
        Vec3 position = Vec3::Zero(), velocity = Vec3::Zero();
    };
    ParticleAt particleAt(std::uint32_t slot) const;
    /// The particle of the last step's largest particle–particle overlap (wall: particle–wall),
    /// statistics().maxPairOverlap's (maxWallOverlap's), as particleAt gives it, but on ranks
    /// without a collective of its own: each rank's largest came with the statistics. A
    /// default ParticleAt when there is none.
    ParticleAt maxOverlapParticle(bool wall) const;
    const std::vector<Wall>& walls() const { return walls_; }
    WallKinematics wallKinematics(std::size_t wall) const;
    const ContactTable& contactTable() const { return table_; }
    const StepStatistics& statistics() const { return stats_; }
    /// Per slot, at the last force evaluation: the sum of the particle's contact forces (its
    /// force without gravity) and its number of touching contacts (particles and walls).
    struct ContactState {
        std::vector<Vec3> force;
        std::vector<std::uint32_t> coordination;
    };
    ContactState contactState() const;
    /// One touching contact of a wall: where it touches and the force on the wall there.
    struct WallContactLoad {
        Vec3 point;   ///< the contact point, world, m
        Vec3 force;   ///< on the wall, N
        Vec3 normal;  ///< out of the wall, world
    };
    /// The touching contacts of wall `w` at the last force evaluation, their forces evaluated
    /// again at the same positions: the elastic normal force exactly; the dashpots see the
    /// velocities at the end of the step (the force pass saw them half a step earlier), and the
    /// tangential spring is advanced once more (by v_t Δt). For a die at rest the difference
    /// is nil; contacts() has the force pass's own values.
    std::vector<WallContactLoad> wallContactLoads(std::size_t w) const;
    /// Every touching contact of the last force evaluation with the force that evaluation gave
    /// it, in list order (the same for any thread count). Recorded only when the scenario has
    /// [output] contacts = true, which costs the force pass a store per contact; nullopt
    /// without it, and after restore() until the first step.
    std::optional<ContactList> contacts() const;
    const std::vector<LostParticle>& lost() const { return lost_; }
    std::uint64_t insertedCount() const { return nextId_; }
    /// True while an insertion (a stream still pouring, or one due later) has not been made.
    bool insertionsPending() const;
    /// When the last insertion made so far was made (a stream: its last batch); 0 if none.
    double lastInsertionTime() const;
    const Scenario& scenario() const { return scenario_; }

    SimulationState state() const;

    /// Replaces a wall's prescribed motion (relative to its initial pose), e.g. to start the
    /// shoe when the powder has settled. The pose must not jump: the new motion should give
    /// the current pose at the current time.
    void setWallMotion(std::size_t wall, const MotionSpec& motion);

    /// SHA-256 of the state (ids, positions, velocities, angular velocities, springs) in id
    /// order: equal hashes mean bit-identical runs.
    std::string stateHash() const;

  private:
    void insertDue(double upToTime);
    /// The particles and walls a new particle must not overlap, at the current wall poses.
    InsertionObstacles insertionObstacles() const;
    /// Adds insertion k's placed particles with its velocity and material.
    void addInserted(const std::vector<NewParticle>& placed, std::size_t k);
    /// UsageError for a stream region with no room outside the walls (at their start poses).
    void checkStreamRegionsAreFree() const;
    /// Refuses JKR pairs whose break gap δ_c (for particles of radius ≤ rMax) is not within the
    /// skin: the neighbour lists would drop a contact that still holds.
    void checkJkrBreakWithinSkin(double rMax) const;
    void takeHistory();
    void rebuild(bool reorder, const std::vector<Vec3>* listPositions);
    void rebuildNow(bool reorder);
    /// Forces and torques of every particle: per block (blockForces), then the statistics.
    void computeForces();
    void kickAndDrift();
    void finishKick() const;
    /// Calls add(slot, force, torque) for every touching cross pair's force on a particle of
    /// block b, in ascending pair order.
    template <typename Add>
    void forEachCrossForceOn(std::uint32_t b, const Add& add) const;
    void addCrossForces(std::uint32_t b) const;
    /// The other ranks' blocks' statistics and wall loads (rank_group.h): the step's
    /// statistics are the whole run's on every rank.
    void shareStatistics(std::uint32_t blocks);
    /// Gives every rank every block's contacts (shareState's half for the contacts).
    void shareContacts();
    /// Gives every rank every block's particles and completes the deferred half-kick
    /// (shareState's half for the particles).
    void shareParticles();
    /// Throws std::logic_error when the state is not shared (shareState) for `what`.
    void requireSharedState(const char* what) const;
    /// ParticleAt from this rank's own copy of the particle.
    ParticleAt localParticleAt(std::uint32_t slot) const;
    /// The particle in `slot` with the step's pending half-kick by force f applied, as
    /// finishKick() applies it: the same bits.
    ParticleAt halfKickedParticleAt(std::uint32_t slot, const Vec3& f) const;
    /// The rank whose blocks hold `slot` in the current cut.
    std::size_t rankHolding(std::uint32_t slot) const;
    /// Per rank, the particles of its blocks' largest pair and wall overlaps (2r, 2r + 1), as
    /// particleAt will give them after this step (shareStatistics).
    std::vector<ParticleAt> rankOverlapParticles_;
    /// The first particle of blocks [first, last) whose position is not finite, or ~0u.
    std::uint32_t firstNonFinite(std::uint32_t first, std::uint32_t last) const;
    /// Throws NonFiniteState when a particle's position stopped being finite.
    void requireFinitePositions() const;
    /// True when insertion k (a stream: its next batch) is due by `upToTime`: what
    /// insertDue() inserts, and what insertionDueBy() asks of every insertion.
    bool insertionDue(std::size_t k, double upToTime) const;
    /// True when an insertion (or a stream's batch) is due by `upToTime`.
    bool insertionDueBy(double upToTime) const;
    /// Whether the lists must be rebuilt after this step's drift, from every rank's particles:
    /// bit 0 a particle moved too far (or a wall), bit 1 one left the domain, bit 2 one's
    /// position is not finite. One collective on ranks.
    std::uint32_t agreeOnDrift() const;
    bool stopWished_ = false, stopAgreed_ = false;
    /// Records the particles outside the domain as lost and removes them (lists to rebuild).
    void removeLost();
    double wallDisplacementSinceRebuild() const;

    Scenario scenario_;
    std::function<void(const std::string&)> warn_;
    const RankGroup* ranks_;
    bool contactsShared_ = true;   ///< every rank holds every block's contacts
    bool particlesShared_ = true;  ///< every rank holds every block's particles
    std::uint64_t stateGathers_ = 0;
    /// Every rank's blocks, cut at the last rebuild or by speed since (rankShares), and that
    /// cut's predicted imbalance (predictedImbalance).
    std::vector<BlockRange> rankShares_;
    BlockExchange exchange_;  ///< its buffers are reused from step to step
    double shareImbalance_ = 1.0;
    double imbalanceSum_ = 0.0, imbalanceMax_ = 1.0;
    std::uint64_t imbalanceCount_ = 0;
    double shareGhostsMean_ = 0.0, shareGhostsMax_ = 0.0;  ///< of the current cut
    double ghostsSum_ = 0.0, ghostsMax_ = 0.0;
    double shareHaloBytesMean_ = 0.0, haloBytesSum_ = 0.0;
    /// Cuts the blocks between the ranks by their weight in the current lists and the ranks'
    /// speeds (rank_balance.h).
    void shareBlocks();
    /// Collective: the ranks' busy times compared; true when they call for a cut now.
    bool speedsCallForACut();
    RankBalance balance_;
    std::vector<std::uint64_t> blockWeights_;  ///< of the current lists (shareBlocks)
    double ownWeight_ = 0.0;                   ///< of this rank's blocks in the current cut
    /// What the ranks send each other between rebuilds (halo_exchange.h), for the current cut.
    HaloExchange halo_;
    ContactTable table_;
    std::vector<Wall> walls_;
    std::vector<WallKinematics> wallNow_, wallAtRebuild_;
    std::vector<std::uint32_t> insertionMaterial_;
    // The second half-kick of a step is deferred and fused with the next step's first
    // half-kick and drift (one pass over the particles instead of two). Anything that looks at
    // velocities applies it first (finishKick); the arithmetic is the same either way, so the
    // results are bit-identical whether or not someone looked.
    mutable Particles particles_;
    mutable bool kickPending_ = false;
    // Likewise the second pass of a force evaluation (adding the cross pairs' forces to the
    // block that does not own them) is fused with the next kick; anything that looks at forces
    // or velocities completes it first.
    mutable bool crossPending_ = false;
    NeighborList pairs_;
    WallContactList wallContacts_;
    std::vector<Vec3> referencePositions_;
    std::vector<PairHistory> pendingPairHistory_;
    std::vector<WallHistory> pendingWallHistory_;
    bool historyTaken_ = false;
    std::vector<char> insertionDone_;
    std::vector<StreamState> streams_;   ///< per insertion (pattern = "stream")
    std::vector<double> batchInterval_;  ///< per insertion: a stream's, else 0
    std::vector<LostParticle> lost_;
    std::vector<CrossForce> crossForces_;
    struct BlockStats {
        std::uint64_t pairContacts = 0, wallContacts = 0, inside = 0;
        OverlapExtreme pair, wall;
    };
    std::vector<BlockStats> blockStats_;
    /// blockWallLoads_[b · walls + w]: block b's share of wall w's load, summed in block order.
    std::vector<WallLoad> blockWallLoads_;
    /// Pass 1 of a force evaluation for block b (or the part of it `part` names): gravity, the
    /// block's own pairs, its wall contacts and the cross pairs it owns (into crossForces_).
    /// Record: also store each contact's force (contacts()); a template parameter, so that
    /// the pass without it is the same code as before.
    /// Which part of a block's force pass to compute: all of it (one process; on ranks, a block
    /// whose cross pairs read no ghost), all but the cross pairs, the cross pairs alone (after
    /// the ghosts' state arrived), or a chunk of kBlockSize of the mirrored pairs (b: the
    /// chunk; halo_exchange.h).
    enum class BlockPart { kAll, kAllButCrossPairs, kCrossPairs, kMirrored };
    template <bool Record>
    void blockForces(std::uint32_t b, BlockPart part);
    /// The cross pairs another rank owns and this one computes for its own particles
    /// (HaloExchange::mirroredPairs), with this rank's copies of their springs and flags.
    std::vector<PairContact> mirrored_;
    std::vector<Vec3> mirroredSpring_;
    std::vector<std::uint8_t> mirroredTouching_;
    /// The block's wall contacts: δ = r − φ along the grid's gradient. Inlined into
    /// blockForces(), as the loop it was.
    template <bool Record>
    [[gnu::always_inline]] void wallForces(std::uint32_t b, BlockStats& st);
    // The contact forces of the last evaluation, when recording ([output] contacts): per
    // within pair (valid where it touches), and per wall contact. Cross pairs keep theirs in
    // crossForces_ anyway.
    struct WallContactForce {
        Vec3 force, normal;
        double overlap;
    };
    bool recordContacts_ = false, contactsRecorded_ = false;
    std::vector<Vec3> withinForce_;
    std::vector<WallContactForce> wallContactForce_;
    /// The statistics of the last evaluation from the blocks', in block order.
    void sumBlockStatistics();
    std::vector<BlockDrift> drift_;
    mutable BlockScheduler scheduler_;
    StepStatistics stats_;
    Vec3 gravity_;
    Vec3 domainMin_, domainMax_;
    double dt_ = 0.0, time_ = 0.0, skin_ = 0.0, contactTime_ = 0.0, rebuildTime_ = 0.0;
    double maxDisplacement_ = 0.0;
    bool anyOutside_ = false;
    std::uint64_t step_ = 0, nextId_ = 0, rebuilds_ = 0;
    std::unique_ptr<tbb::task_arena> arena_;
};

}  // namespace sdfdem
