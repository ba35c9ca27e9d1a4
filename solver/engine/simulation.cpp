#include "solver/engine/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.h"
#include "core/sha256.h"
#include "sdfgrid/grid_io.h"
#include "sdfgrid/grid_validation.h"
#include "solver/engine/insertion.h"
#include "solver/engine/pair_force_batch.h"
#include "solver/engine/spatial_order.h"
#include "solver/engine/time_step_check.h"

namespace sdfdem {

namespace {

/// Busy time for the ranks' balance (rank_balance.h).
double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// A pair apart by √dist2 that touched at the last step still touches if its law is JKR and
/// the gap has not reached the break (contact_law.h's jkrHolds). Out of line: it is the pair
/// loop's cold path (pairs that just parted), kept out of the loop's code.
[[gnu::noinline]] bool jkrContactHolds(const PairLaw& law, double ri, double rj, double dist2) {
    return (law.features & kJkr) && jkrHolds(law, ri * rj / (ri + rj), ri + rj - std::sqrt(dist2));
}

Vec3 toVec(const Vec3Spec& v) {
    return Vec3(v[0], v[1], v[2]);
}

std::uint32_t blockCountOf(std::size_t n) {
    return static_cast<std::uint32_t>((n + kBlockSize - 1) / kBlockSize);
}

/// The most steps a particle that left the domain stays in the simulation when no rebuild
/// comes sooner (Simulation::step).
constexpr double kMaxStepsOutside = 100.0;

/// True when x lies outside the box [lo, hi] (the domain: particles there are removed), or is
/// not a point at all: written as "not inside", a NaN coordinate counts as outside, so the one
/// test of the drift pass also finds a state that stopped being finite (requireFinitePositions).
bool outsideBox(const Vec3& x, const Vec3& lo, const Vec3& hi) {
    return !((x.array() >= lo.array()).all() && (x.array() <= hi.array()).all());
}

/// The arrays and constants of one kick-and-drift pass (Simulation::kickAndDrift).
struct KickArrays {
    Vec3 *x, *v, *w;
    const Vec3 *f, *t;
    const double *invMass, *invInertia;
    const Vec3* reference;  ///< positions at the last rebuild, or null
    Vec3 lo, hi;            ///< the domain
    double half, dt;        ///< Δt/2, Δt
    bool pending;           ///< the last step's second half-kick is still to be added
};

/// Particles [first, last): v += Δt/2 F/m, ω += Δt/2 T/I, x += Δt v. The last step's second
/// half-kick, when pending, is added on its own first, as finishKick() would: a restart that
/// took it there continues bit-identically.
BlockDrift kickAndDriftBlock(const KickArrays& a, std::uint32_t first, std::uint32_t last) {
    // The arrays in locals, neither a's members nor a lambda's captures: Eigen's stores may
    // alias those as far as the compiler knows, so they were reloaded for every particle (the
    // pass took 2.5 % longer on the Hertz lattice).
    Vec3* const x = a.x;
    Vec3* const v = a.v;
    Vec3* const w = a.w;
    const Vec3* const f = a.f;
    const Vec3* const t = a.t;
    const double* const invMass = a.invMass;
    const double* const invInertia = a.invInertia;
    const Vec3* const reference = a.reference;
    const Vec3 lo = a.lo, hi = a.hi;
    const double half = a.half, dt = a.dt;
    const bool pending = a.pending;
    double m = 0.0;
    bool outside = false;
    for (std::uint32_t k = first; k < last; ++k) {
        const double h = half * invMass[k], alpha = half * invInertia[k];
        Vec3 vk = v[k], wk = w[k];
        if (pending) {
            vk += h * f[k];
            wk += alpha * t[k];
        }
        vk += h * f[k];
        wk += alpha * t[k];
        v[k] = vk;
        w[k] = wk;
        const Vec3 xk = x[k] + dt * vk;
        x[k] = xk;
        outside = outside | outsideBox(xk, lo, hi);
        if (reference) m = std::max(m, (xk - reference[k]).squaredNorm());
    }
    return BlockDrift{m, outside};
}

/// The grid file of a wall without grid_name must hold one grid: which of several is the wall
/// is not guessed (a die file with its shoe in it would give the wrong one quietly).
void requireTheOnlyGrid(const WallSpec& spec) {
    if (!spec.gridName.empty()) return;
    const std::vector<GridListing> grids = listGrids(spec.gridFile);
    if (grids.size() <= 1) return;
    std::string names;
    for (const GridListing& g : grids)
        names += fmt::format("{}'{}' ({})", names.empty() ? "" : ", ", g.name, g.valueType);
    throw UsageError(fmt::format("'{}' holds {} grids, {}: which one is the wall?",
                                 spec.gridFile.string(), grids.size(), names),
                     fmt::format("name it in the wall: grid_name = \"{}\"", grids.front().name));
}

}  // namespace

Simulation::Simulation(const Scenario& scenario, std::function<void(const std::string&)> warn,
                       const RankGroup& ranks)
    : scenario_(scenario), warn_(std::move(warn)), ranks_(&ranks), table_(scenario) {
    const SimulationSpec& sim = scenario_.simulation;
    dt_ = sim.timeStep;
    recordContacts_ = scenario_.output.contacts;
    gravity_ = toVec(sim.gravity);
    domainMin_ = toVec(scenario_.domain.min);
    domainMax_ = toVec(scenario_.domain.max);
    arena_ = sim.threads > 0 ? std::make_unique<tbb::task_arena>(sim.threads)
                             : std::make_unique<tbb::task_arena>();

    double dMax = 0.0;
    for (const InsertionSpec& ins : scenario_.insertions) {
        insertionMaterial_.push_back(table_.materialIndex(ins.material, ins.where));
        // Every insertion, also those due later, before any of them allocates.
        checkRandomInsertionFits(ins, scenario_.materials[insertionMaterial_.back()].density);
        dMax = std::max(dMax, largestDiameter(ins.diameter));
        if ((toVec(ins.regionMin).array() < domainMin_.array()).any() ||
            (toVec(ins.regionMax).array() > domainMax_.array()).any()) {
            if (ins.pattern != InsertionSpec::Pattern::List)
                throw UsageError(fmt::format("{}: the insertion region is not inside the domain "
                                             "{}",
                                             ins.where, scenario_.domain.where),
                                 "enlarge [domain] or move the region into it");
        }
        batchInterval_.push_back(ins.pattern == InsertionSpec::Pattern::Stream
                                     ? streamBatchInterval(ins, gravity_)
                                     : 0.0);
        for (const Vec3Spec& p : ins.positions)
            if ((toVec(p).array() < domainMin_.array()).any() ||
                (toVec(p).array() > domainMax_.array()).any())
                throw UsageError(fmt::format("{}: position [{}, {}, {}] is outside the domain",
                                             ins.where, p[0], p[1], p[2]),
                                 "enlarge [domain] or move the particle into it");
    }
    skin_ = sim.skin >= 0.0 ? sim.skin : 0.1 * dMax;
    if (!(skin_ > 0.0)) skin_ = 1e-5;  // no particles yet: any positive skin works

    checkJkrBreakWithinSkin(0.5 * dMax);

    const TimeStepReport ts = checkTimeStep(scenario_, table_, warn_);
    contactTime_ = ts.contactTime;

    for (const WallSpec& spec : scenario_.walls) {
        Wall wall;
        wall.name = spec.name;
        wall.material = table_.materialIndex(spec.material, spec.where);
        for (std::uint32_t m = 0; m < table_.materialCount(); ++m) {
            wall.laws.push_back(table_.law(m, wall.material));
            if (spec.limitForce) wall.laws.back().features |= kLimitForce;
        }
        wall.motion = WallMotion(spec.pose, spec.motion);
        if (spec.kind == WallSpec::Kind::Plane) {
            const Vec3 normal = toVec(spec.planeNormal);
            wall.shape = WallShape::plane(toVec(spec.planePoint), normal);
        } else {
            WallGridRequirements need;
            need.minExteriorBandM = 0.5 * dMax + skin_;
            need.purpose = fmt::format("particles of radius {:.4g} mm plus the skin {:.4g} mm",
                                       0.5 * dMax * 1e3, skin_ * 1e3);
            try {
                // One copy of the grid per machine: its first rank reads and checks the file.
                wall.shape = WallShape::fromPackedGrid(ranks.oneCopyPerMachine([&] {
                    requireTheOnlyGrid(spec);
                    WallGrid grid = loadWallGrid(spec.gridFile, spec.gridName, need);
                    for (const std::string& w : grid.warnings)
                        if (warn_) warn_(fmt::format("wall '{}': {}", spec.name, w));
                    return packWallGrid(grid);
                }));
            } catch (const InputError& e) {
                throw UsageError(fmt::format("{}: {}", spec.whereGrid, e.what()), e.hint());
            }
        }
        walls_.push_back(std::move(wall));
    }
    if (walls_.size() > 65535)  // WallContact keeps the wall in 16 bits
        throw UsageError(fmt::format("{} walls: at most 65535 are supported", walls_.size()),
                         "merge walls that do not move relative to each other into one grid");
    wallNow_.resize(walls_.size());
    wallAtRebuild_.resize(walls_.size());
    insertionDone_.assign(scenario_.insertions.size(), 0);
    streams_.assign(scenario_.insertions.size(), StreamState{});
    for (std::size_t w = 0; w < walls_.size(); ++w) wallNow_[w] = walls_[w].motion.at(0.0);
    checkStreamRegionsAreFree();
}

Simulation::~Simulation() = default;

WallKinematics Simulation::wallKinematics(std::size_t w) const {
    return walls_[w].motion.at(time_);
}

void Simulation::initialize() {
    arena_->execute([&] {
        for (std::size_t w = 0; w < walls_.size(); ++w) wallNow_[w] = walls_[w].motion.at(0.0);
        insertDue(0.5 * dt_);
        rebuildNow(true);
        computeForces();
    });
}

InsertionObstacles Simulation::insertionObstacles() const {
    InsertionObstacles obstacles;
    obstacles.positions = &particles_.position;
    obstacles.radii = &particles_.radius;
    if (!walls_.empty())
        obstacles.wallDistance = [this](const Vec3& x) {
            double phi = std::numeric_limits<double>::infinity();
            for (std::size_t w = 0; w < walls_.size(); ++w) {
                WallSample s;
                if (walls_[w].shape.sample(wallNow_[w].pose.toWall(x), s))
                    phi = std::min(phi, s.phi);
            }
            return phi;
        };
    return obstacles;
}

void Simulation::addInserted(const std::vector<NewParticle>& placed, std::size_t k) {
    const InsertionSpec& ins = scenario_.insertions[k];
    const double density = scenario_.materials[insertionMaterial_[k]].density;
    for (const NewParticle& p : placed)
        particles_.add(nextId_++, p.position, toVec(ins.velocity), toVec(ins.angularVelocity),
                       p.radius, density, insertionMaterial_[k]);
}

void Simulation::insertDue(double upToTime) {
    for (std::size_t k = 0; k < scenario_.insertions.size(); ++k) {
        const InsertionSpec& ins = scenario_.insertions[k];
        if (insertionDone_[k] || ins.time > upToTime) continue;
        const double density = scenario_.materials[insertionMaterial_[k]].density;
        if (ins.pattern == InsertionSpec::Pattern::Stream) {
            // Every batch due by now, each seeing the ones before it as obstacles.
            StreamState& st = streams_[k];
            while (insertionDue(k, upToTime))
                addInserted(placeStreamBatch(ins, batchInterval_[k], scenario_.simulation.seed, k,
                                             density, insertionObstacles(), st, warn_),
                            k);
            insertionDone_[k] = st.done ? 1 : 0;
            continue;
        }
        addInserted(
            placeInsertion(ins, scenario_.simulation.seed, k, density, insertionObstacles()), k);
        insertionDone_[k] = 1;
    }
}

bool Simulation::insertionDue(std::size_t k, double upToTime) const {
    const InsertionSpec& ins = scenario_.insertions[k];
    if (insertionDone_[k] || ins.time > upToTime) return false;
    if (ins.pattern != InsertionSpec::Pattern::Stream) return true;
    const StreamState& st = streams_[k];
    return !st.done && streamBatchTime(ins, batchInterval_[k], st.batches) <= upToTime;
}

bool Simulation::insertionDueBy(double upToTime) const {
    for (std::size_t k = 0; k < scenario_.insertions.size(); ++k)
        if (insertionDue(k, upToTime)) return true;
    return false;
}

bool Simulation::insertionsPending() const {
    return std::any_of(insertionDone_.begin(), insertionDone_.end(), [](char d) { return !d; });
}

double Simulation::lastInsertionTime() const {
    double last = 0.0;
    for (std::size_t k = 0; k < scenario_.insertions.size(); ++k) {
        const InsertionSpec& ins = scenario_.insertions[k];
        if (ins.pattern == InsertionSpec::Pattern::Stream) {
            if (streams_[k].batches > 0)
                last = std::max(last,
                                streamBatchTime(ins, batchInterval_[k], streams_[k].batches - 1));
        } else if (insertionDone_[k]) {
            last = std::max(last, ins.time);
        }
    }
    return last;
}

void Simulation::checkStreamRegionsAreFree() const {
    for (const InsertionSpec& ins : scenario_.insertions) {
        if (ins.pattern != InsertionSpec::Pattern::Stream || !ins.avoidWalls || walls_.empty())
            continue;
        // 5 × 5 × 5 points of the region: one in the walls' free space is enough to pour.
        const Vec3 lo = toVec(ins.regionMin), hi = toVec(ins.regionMax);
        const double r = 0.5 * smallestDiameter(ins.diameter);
        const auto phi = insertionObstacles().wallDistance;
        bool free = false;
        for (int i = 0; i < 125 && !free; ++i) {
            const Vec3 f((i % 5) / 4.0, (i / 5 % 5) / 4.0, (i / 25) / 4.0);
            free = phi(lo + f.cwiseProduct(hi - lo)) > r;
        }
        if (!free)
            throw UsageError(fmt::format("{}: the stream's region lies inside the walls: no point "
                                         "of it has room for a particle",
                                         ins.where),
                             "move the region into the free space above the shoe or die");
    }
}

void Simulation::checkJkrBreakWithinSkin(double rMax) const {
    // A JKR contact holds until the gap reaches δ_c. A rebuild lists the pairs and wall contacts
    // closer than the skin, so a contact that still holds must be within it.
    for (std::uint32_t a = 0; a < table_.materialCount(); ++a)
        for (std::uint32_t b = 0; b < table_.materialCount(); ++b) {
            const PairLaw& law = table_.law(a, b);
            if (!(law.features & kJkr)) continue;
            const double breakGap = law.jkrBreak * std::cbrt(rMax);
            if (breakGap >= skin_)
                throw UsageError(
                    fmt::format("{}: the JKR contact of '{}'/'{}' breaks at gaps up to {:.3g} m "
                                "(W = {:.3g} J/m²), beyond the neighbour skin {:.3g} m",
                                scenario_.contact.where, table_.names()[a], table_.names()[b],
                                breakGap, law.workOfAdhesion, skin_),
                    fmt::format("give [simulation] skin > {:.3g} m, or a smaller "
                                "work_of_adhesion",
                                breakGap));
        }
}

void Simulation::takeHistory() {
    if (historyTaken_) return;
    shareContacts();
    pendingPairHistory_ = pairs_.history(particles_.id);
    pendingWallHistory_ = wallContacts_.history(particles_.id);
    historyTaken_ = true;
}

void Simulation::rebuild(bool reorder, const std::vector<Vec3>* listPositions) {
    // Springs are carried by particle ids, so reordering and list changes keep them. They are
    // taken while the old lists still match the slots.
    takeHistory();
    if (reorder && particles_.size() > 1) {
        // Blocks are subtrees of a k-d tree, in Morton order of their cells inside.
        const double rMax = *std::max_element(particles_.radius.begin(), particles_.radius.end());
        particles_.permute(kdTreeOrder(particles_.position, kBlockSize, 2.0 * rMax + skin_));
    }
    const std::vector<Vec3>& x = listPositions ? *listPositions : particles_.position;
    pairs_.build(x, particles_.radius, particles_.id, skin_, pendingPairHistory_);
    wallContacts_.build(x, particles_.radius, particles_.id, skin_, walls_, wallAtRebuild_,
                        pendingWallHistory_);
    pendingPairHistory_.clear();
    pendingWallHistory_.clear();
    historyTaken_ = false;
    referencePositions_ = x;
    crossForces_.resize(pairs_.cross.size());
    if (recordContacts_) {
        withinForce_.resize(pairs_.within.size());
        wallContactForce_.resize(wallContacts_.contacts.size());
    }
    blockStats_.resize(pairs_.blockCount());
    contactsShared_ = true;  // every rank built the same lists from the same history
    shareBlocks();
}

void Simulation::shareBlocks() {
    // A block's force pass costs about one unit per particle (gravity, the kick), per pair
    // candidate (the distance test; the touching ones more) and per wall contact candidate.
    const std::uint32_t blocks = blockCountOf(particles_.size());
    blockWeights_.resize(blocks);
    for (std::uint32_t b = 0; b < blocks; ++b)
        blockWeights_[b] = std::min<std::size_t>(kBlockSize, particles_.size() - b * kBlockSize) +
                           (pairs_.withinStart[b + 1] - pairs_.withinStart[b]) +
                           (pairs_.crossStart[b + 1] - pairs_.crossStart[b]) +
                           (wallContacts_.blockStart[b + 1] - wallContacts_.blockStart[b]);
    // By the ranks' speeds once they were measured (rank_balance.h), else evenly.
    const std::vector<double>& speeds = balance_.speeds();
    rankShares_ = speeds.empty() ? rankShares(blockWeights_, ranks_->size())
                                 : rankShares(blockWeights_, speeds);
    shareImbalance_ = predictedImbalance(blockWeights_, rankShares_, speeds);
    const BlockRange own = rankShares_[static_cast<std::size_t>(ranks_->rank())];
    ownWeight_ = 0.0;
    for (std::uint32_t b = own.first; b < own.last; ++b)
        ownWeight_ += static_cast<double>(blockWeights_[b]);
    shareGhostsMean_ = shareGhostsMax_ = shareHaloBytesMean_ = 0.0;
    const int ranks = ranks_->size();
    if (ranks == 1) return;
    halo_.build(pairs_, rankShares_, ranks_->rank());
    // This rank's copies of the pairs it mirrors, as the lists hold them now (every rank holds
    // every contact at a cut), advanced here as their owner advances its own.
    const std::vector<std::uint32_t>& mirrored = halo_.mirroredPairs();
    mirrored_.resize(mirrored.size());
    mirroredSpring_.resize(mirrored.size());
    mirroredTouching_.resize(mirrored.size());
    for (std::size_t k = 0; k < mirrored.size(); ++k) {
        mirrored_[k] = pairs_.cross[mirrored[k]];
        mirroredSpring_[k] = pairs_.crossSpring[mirrored[k]];
        mirroredTouching_[k] = pairs_.crossTouching[mirrored[k]];
    }
    double sum = 0.0;
    for (const std::size_t g : halo_.ghostsPerRank()) {
        sum += static_cast<double>(g);
        shareGhostsMax_ = std::max(shareGhostsMax_, static_cast<double>(g));
    }
    shareGhostsMean_ = sum / ranks;
    double bytes = 0.0;
    for (const std::size_t b : halo_.haloBytesPerRank()) bytes += static_cast<double>(b);
    shareHaloBytesMean_ = bytes / ranks;
}

bool Simulation::speedsCallForACut() {
    const double measured = balance_.compare(*ranks_);
    if (measured <= 0.0) return false;
    const std::vector<BlockRange> cut = rankShares(blockWeights_, balance_.speeds());
    return balance_.worthCutting(measured,
                                 predictedImbalance(blockWeights_, cut, balance_.speeds()));
}

Simulation::RankLoad Simulation::rankLoad() const {
    if (imbalanceCount_ == 0) return {};
    const double evaluations = static_cast<double>(imbalanceCount_);
    const RankBalance::Report busy = balance_.report();
    return {imbalanceSum_ / evaluations,
            imbalanceMax_,
            ghostsSum_ / evaluations,
            ghostsMax_,
            haloBytesSum_ / evaluations,
            busy.meanBusyImbalance,
            busy.maxBusyImbalance,
            busy.comparisons,
            busy.cuts};
}

void Simulation::rebuildNow(bool reorder) {
    wallAtRebuild_ = wallNow_;
    rebuildTime_ = time_;
    ++rebuilds_;
    rebuild(reorder, nullptr);
}

double Simulation::wallDisplacementSinceRebuild() const {
    double d = 0.0;
    for (std::size_t w = 0; w < walls_.size(); ++w)
        d = std::max(d, walls_[w].displacementBetween(wallNow_[w], wallAtRebuild_[w]));
    return d;
}

void Simulation::computeForces() {
    const std::uint32_t blocks = blockCountOf(particles_.size());
    blockStats_.assign(blocks, BlockStats{});
    blockWallLoads_.assign(static_cast<std::size_t>(blocks) * walls_.size(), WallLoad{});
    // Pass 1, per block of this rank's: gravity, the block's own pairs (applied to both
    // particles), its wall contacts, and the cross pairs it owns (into the buffer).
    SDFDEM_ASSERT(rankShares_.size() == static_cast<std::size_t>(ranks_->size()) &&
                      rankShares_.back().last == blocks,
                  "the ranks' shares are cut from the current lists");
    const BlockRange own = rankShares_[static_cast<std::size_t>(ranks_->rank())];
    const std::uint32_t first = own.first;
    imbalanceSum_ += shareImbalance_;
    imbalanceMax_ = std::max(imbalanceMax_, shareImbalance_);
    ghostsSum_ += shareGhostsMean_;
    haloBytesSum_ += shareHaloBytesMean_;
    ghostsMax_ = std::max(ghostsMax_, shareGhostsMax_);
    ++imbalanceCount_;
    // Parts of blocks, each on the scheduler's threads, with or without recording.
    const auto forParts = [&](std::uint32_t count, const auto& blockOf, const auto& partOf) {
        if (recordContacts_)
            scheduler_.run(count,
                           [&](std::uint32_t k) { blockForces<true>(blockOf(k), partOf(k)); });
        else
            scheduler_.run(count,
                           [&](std::uint32_t k) { blockForces<false>(blockOf(k), partOf(k)); });
    };
    const bool onRanks = ranks_->size() > 1;
    const auto busyStart = std::chrono::steady_clock::now();
    // On ranks, the cross pairs that read ghosts wait for them: everything else is computed
    // while the ghosts' state travels (HaloExchange::startKinematics, in step()).
    forParts(
        own.last - first, [first](std::uint32_t k) { return first + k; },
        [&](std::uint32_t k) {
            return onRanks && halo_.waitsForGhosts(first + k) ? BlockPart::kAllButCrossPairs
                                                              : BlockPart::kAll;
        });
    contactsRecorded_ = recordContacts_;
    if (!onRanks) {
        // The cross pairs' second half, adding their forces to the other block, is left to the
        // next pass over the particles (addCrossForces).
        crossPending_ = true;
    } else {
        balance_.addBusy(secondsSince(busyStart), ownWeight_);
        if (halo_.inFlight())  // started after the drift (step)
            halo_.finishKinematics(*ranks_, particles_.position.data(), particles_.velocity.data(),
                                   particles_.angularVelocity.data());
        const auto crossStart = std::chrono::steady_clock::now();
        // Then the cross pairs with ghosts: this rank's blocks' and, for its own particles, those
        // other ranks own (mirrored); so every entry of a cross pair that reaches this rank's
        // particles is here, and the second half comes now, for this rank's blocks. Each rank
        // integrates its own particles, and only the statistics go to all.
        const std::vector<std::uint32_t>& waiting = halo_.blocksWaitingForGhosts();
        forParts(
            static_cast<std::uint32_t>(waiting.size()), [&](std::uint32_t k) { return waiting[k]; },
            [](std::uint32_t) { return BlockPart::kCrossPairs; });
        forParts(
            blockCountOf(mirrored_.size()), [](std::uint32_t k) { return k; },
            [](std::uint32_t) { return BlockPart::kMirrored; });
        scheduler_.run(own.last - first, [&](std::uint32_t b) { addCrossForces(first + b); });
        balance_.addBusySeconds(secondsSince(crossStart));
        shareStatistics(blocks);
        contactsShared_ = false;
        particlesShared_ = false;  // the other ranks' particles' new forces are theirs
    }
    sumBlockStatistics();
}

template <bool Record>
inline void Simulation::wallForces(std::uint32_t b, BlockStats& st) {
    // Raw pointers in locals, as in blockForces().
    Particles& P = particles_;
    const Vec3* const x = P.position.data();
    const Vec3* const v = P.velocity.data();
    const Vec3* const w = P.angularVelocity.data();
    Vec3* const force = P.force.data();
    Vec3* const torque = P.torque.data();
    const double* const radius = P.radius.data();
    const double* const mass = P.mass.data();
    const std::uint32_t* const material = P.material.data();
    const double dt = dt_;
    WallLoad* const loads = blockWallLoads_.data() + static_cast<std::size_t>(b) * walls_.size();
    std::uint32_t lastInside = ~0u;
    for (std::uint32_t k = wallContacts_.blockStart[b]; k < wallContacts_.blockStart[b + 1]; ++k) {
        WallContact& c = wallContacts_.contacts[k];
        const std::uint32_t i = c.particle;
        const WallKinematics& kin = wallNow_[c.wall];
        WallSample s;
        const double r = radius[i];
        const PairLaw& law = walls_[c.wall].laws[material[i]];
        // Touching, or a JKR contact that holds past δ = 0 (contact_law.h).
        if (!walls_[c.wall].shape.sample(kin.pose.toWall(x[i]), wallContacts_.cells[k], s) ||
            (s.phi >= r && !(c.touching && (law.features & kJkr) && jkrHolds(law, r, r - s.phi)))) {
            c.spring.setZero();
            c.touching = 0;
            continue;
        }
        if (s.phi < 0.0 && lastInside != i) {
            ++st.inside;
            lastInside = i;
        }
        const double gradNorm = s.gradient.norm();
        if (!(gradNorm > 1e-6)) {
            // Deep inside the wall's material, where the grid holds a constant: there is no
            // direction to push. The particle is counted as inside and gets no force.
            c.spring.setZero();
            c.touching = 0;
            continue;
        }
        c.touching = 1;
        // Contact with the wall: δ = r − φ, n = R ∇φ/|∇φ| (out of the wall, into i).
        const Vec3 n = kin.pose.rotation * (s.gradient * (1.0 / gradNorm));
        const double overlap = r - s.phi;
        const double a = r - 0.5 * overlap;
        const Vec3 contactPoint = x[i] - a * n;
        const Vec3 vRel = v[i] - (a * w[i]).cross(n) - kin.velocityAt(contactPoint);
        // The overlap's circle on the wall: a² = r² − (r − δ)² = δ (2r − δ).
        const ContactForce cf = evaluateContact(law, mass[i], n, overlap, vRel, w[i], r,
                                                overlap * (2.0 * r - overlap), dt, c.spring);
        if constexpr (Record) wallContactForce_[k] = {cf.force, n, overlap};
        force[i] += cf.force;
        torque[i] += -a * n.cross(cf.tangential) + cf.rollTorque;
        // Newton's third law: the wall gets −F at the contact point and −M_r.
        WallLoad& load = loads[c.wall];
        load.force -= cf.force;
        load.torque -= (contactPoint - kin.pose.translation).cross(cf.force) + cf.rollTorque;
        ++st.wallContacts;
        st.wall.offer(overlap / r, i, c.wall);
    }
}

template <bool Record>
void Simulation::blockForces(std::uint32_t b, BlockPart part) {
    // The loops read the arrays through raw pointers held in locals: Eigen's vector stores may
    // alias anything, so data reached through references (P's vectors, members) would be
    // reloaded from memory after every store.
    Particles& P = particles_;
    const Vec3* const x = P.position.data();
    const Vec3* const v = P.velocity.data();
    const Vec3* const w = P.angularVelocity.data();
    Vec3* const force = P.force.data();
    Vec3* const torque = P.torque.data();
    const double* const radius = P.radius.data();
    const double* const mass = P.mass.data();
    const double* const invMass = P.invMass.data();
    const std::uint32_t* const material = P.material.data();
    const PairLaw* const laws = table_.laws();
    const std::uint32_t materials = table_.materialCount();
    const double dt = dt_;
    const Vec3 g = gravity_;
    // The cross pairs of a block whose ghosts are under way come in a part of their own,
    // after the rest: the statistics go on from where that part left them, in the same order.
    BlockStats st = part == BlockPart::kCrossPairs ? blockStats_[b] : BlockStats{};
    const std::uint32_t first = b * kBlockSize;
    const std::uint32_t last = std::min<std::uint32_t>(first + kBlockSize, P.size());
    if (part == BlockPart::kAll || part == BlockPart::kAllButCrossPairs)
        for (std::uint32_t k = first; k < last; ++k) {
            force[k] = mass[k] * g;
            torque[k].setZero();
        }
    // Pairs are tested in list order; the touching ones are gathered kPairLanes at a time and
    // evaluated together (pair_force_batch.h), and their results are applied in list order, so
    // every particle sums its forces in the same order as one pair at a time. Two batches
    // alternate: a full batch is evaluated only once the next one is full, so that its lanes,
    // stored one number at a time, are read back as vectors long after (a vector load right
    // behind the narrow stores it reads waits for them to retire). A lambda, not a function of
    // its own, and forced inline: inlined here, the loop keeps its bounds and lane counter in
    // registers (left to itself, GCC stopped inlining one of its two uses once the JKR test
    // made it larger: 7 % slower on the linear lattice).
    PairBatch batches[2];
    std::uint32_t lanePairs[2][kPairLanes];
    PairBatchResult res;
    auto forTouchingPairs = [&](const PairContact* list, Vec3* springs, std::uint8_t* touching,
                                std::uint32_t begin, std::uint32_t end, auto&& apply)
        __attribute__((always_inline)) {
        int cur = 0, n = 0;
        bool previousFull = false;
        auto evaluate = [&](int which, int count) {
            batches[which].padFrom(count);
            pairForceBatch(batches[which], dt, res);
            for (int l = 0; l < count; ++l) {
                const std::uint32_t p = lanePairs[which][l];
                springs[p] = Vec3(res.sx[l], res.sy[l], res.sz[l]);
                touching[p] = 1;
                ++st.pairContacts;
                st.pair.offer(res.overlapRatio[l], list[p].i, list[p].j);
                apply(p, l);
            }
        };
        for (std::uint32_t p = begin; p < end; ++p) {
            const std::uint32_t i = list[p].i, j = list[p].j;
            const Vec3 d = x[i] - x[j];
            const double ri = radius[i], rj = radius[j];
            const double reach = ri + rj;
            const double dist2 = d.squaredNorm();
            // Touching, or a JKR contact that holds past δ = 0 (contact_law.h). The law is
            // looked up only for the pairs that need it: most candidates do not touch.
            if (dist2 < reach * reach ||
                (touching[p] &&
                 jkrContactHolds(laws[material[i] * materials + material[j]], ri, rj, dist2))) {
                batches[cur].set(n, d, ri, rj, v[i] - v[j], w[i], w[j], springs[p], invMass[i],
                                 invMass[j], &laws[material[i] * materials + material[j]]);
                lanePairs[cur][n] = p;
                if (++n == kPairLanes) {
                    if (previousFull) evaluate(cur ^ 1, kPairLanes);
                    previousFull = true;
                    cur ^= 1;
                    n = 0;
                }
            } else if (touching[p]) {
                // Apart: the contact and its history end. The flag keeps the springs of the
                // many distant pairs out of the cache.
                springs[p].setZero();
                touching[p] = 0;
            }
        }
        if (previousFull) evaluate(cur ^ 1, kPairLanes);
        if (n > 0) evaluate(cur, n);
    };
    // A cross pair's buffer entry: the force on i and the torques on i and j.
    const auto crossEntry = [&](int l) {
        return CrossForce{Vec3(res.fx[l], res.fy[l], res.fz[l]),
                          Vec3(res.tix[l], res.tiy[l], res.tiz[l]),
                          Vec3(res.tjx[l], res.tjy[l], res.tjz[l])};
    };
    CrossForce* const crossOut = crossForces_.data();
    if (part == BlockPart::kMirrored) {
        // Chunk b of the cross pairs another rank owns and this one computes for its own
        // particle j (halo_exchange.h), on this rank's copies of their springs and flags: the
        // owner's arithmetic on the same values. The owner's statistics count them.
        const std::uint32_t begin = b * kBlockSize;
        const std::uint32_t end = std::min<std::uint32_t>(
            begin + kBlockSize, static_cast<std::uint32_t>(mirrored_.size()));
        const std::uint32_t* const index = halo_.mirroredPairs().data();
        forTouchingPairs(mirrored_.data(), mirroredSpring_.data(), mirroredTouching_.data(), begin,
                         end, [&](std::uint32_t p, int l) { crossOut[index[p]] = crossEntry(l); });
        std::uint8_t* const touching = pairs_.crossTouching.data();
        for (std::uint32_t p = begin; p < end; ++p) touching[index[p]] = mirroredTouching_[p];
        return;
    }
    const PairContact* const within = pairs_.within.data();
    Vec3* const withinForce = withinForce_.data();
    if (part != BlockPart::kCrossPairs) {
        forTouchingPairs(within, pairs_.withinSpring.data(), pairs_.withinTouching.data(),
                         pairs_.withinStart[b], pairs_.withinStart[b + 1],
                         [&](std::uint32_t p, int l) {
                             const std::uint32_t i = within[p].i, j = within[p].j;
                             const Vec3 f(res.fx[l], res.fy[l], res.fz[l]);
                             if constexpr (Record) withinForce[p] = f;
                             force[i] += f;
                             force[j] -= f;
                             torque[i] += Vec3(res.tix[l], res.tiy[l], res.tiz[l]);
                             torque[j] += Vec3(res.tjx[l], res.tjy[l], res.tjz[l]);
                         });
        wallForces<Record>(b, st);
    }
    // Only touching cross pairs get a buffer entry: pass 2 reads their flags.
    if (part != BlockPart::kAllButCrossPairs)
        forTouchingPairs(pairs_.cross.data(), pairs_.crossSpring.data(),
                         pairs_.crossTouching.data(), pairs_.crossStart[b],
                         pairs_.crossStart[b + 1],
                         [&](std::uint32_t p, int l) { crossOut[p] = crossEntry(l); });
    blockStats_[b] = st;
}

void Simulation::shareStatistics(std::uint32_t blocks) {
    if (ranks_->size() == 1 || blocks == 0) return;
    // This rank's largest overlaps over its blocks, in block order as sumBlockStatistics takes
    // them: the whole run's largest is the largest of the ranks', the lowest rank's on a tie,
    // so its particle travels here, with the statistics, and not in a gather of its own.
    const BlockRange own = rankShares_[static_cast<std::size_t>(ranks_->rank())];
    OverlapExtreme pair, wall;
    for (std::uint32_t b = own.first; b < own.last; ++b) {
        pair.offer(blockStats_[b].pair.ratio, blockStats_[b].pair.slot, blockStats_[b].pair.other);
        wall.offer(blockStats_[b].wall.ratio, blockStats_[b].wall.slot, blockStats_[b].wall.other);
    }
    rankOverlapParticles_.assign(2 * static_cast<std::size_t>(ranks_->size()), ParticleAt{});
    // After this force pass (its cross forces added) the step's kick is pending: the velocity
    // particleAt will give.
    const auto kicked = [&](std::uint32_t slot) {
        return slot == OverlapExtreme::kNoSlot ? ParticleAt{}
                                               : halfKickedParticleAt(slot, particles_.force[slot]);
    };
    const std::size_t me = 2 * static_cast<std::size_t>(ranks_->rank());
    rankOverlapParticles_[me] = kicked(pair.slot);
    rankOverlapParticles_[me + 1] = kicked(wall.slot);
    const std::size_t walls = walls_.size();
    BlockExchange& x = exchange_;
    x.clearFields();
    x.addPerRank(rankOverlapParticles_.data(), 2);
    x.add(blockStats_.data(), [](BlockRange r) { return Span{r.first, r.last}; });
    x.add(blockWallLoads_.data(), [walls](BlockRange r) {
        return Span{r.first * walls, r.last * walls};
    });
    x.run(*ranks_, rankShares_);
}

void Simulation::shareState() {
    shareContacts();
    shareParticles();
}

void Simulation::shareParticles() {
    if (particlesShared_) return;
    const std::uint32_t blocks = blockCountOf(particles_.size());
    const std::size_t n = particles_.size();
    const auto particleSlice = [n](BlockRange r) {
        // A rank with no blocks after the last, partial one holds the empty span at n.
        return Span{std::min(n, std::size_t{r.first} * kBlockSize),
                    std::min(n, std::size_t{r.last} * kBlockSize)};
    };
    BlockExchange& x = exchange_;
    x.clearFields();
    x.add(particles_.position.data(), particleSlice);
    x.add(particles_.velocity.data(), particleSlice);
    x.add(particles_.angularVelocity.data(), particleSlice);
    x.add(particles_.force.data(), particleSlice);
    x.add(particles_.torque.data(), particleSlice);
    drift_.resize(blocks);  // none yet after initialize() or restore()
    x.add(drift_.data(), [](BlockRange r) { return Span{r.first, r.last}; });
    if (blocks > 0) x.run(*ranks_, rankShares_);
    particlesShared_ = true;
    ++stateGathers_;
    // Every rank completes every particle's half-kick now, so that all of them go on from the
    // same state (one that looked at the particles alone would otherwise kick twice).
    finishKick();
}

void Simulation::shareContacts() {
    if (contactsShared_) return;
    const std::uint32_t blocks = blockCountOf(particles_.size());
    const auto withinSlice = [this](BlockRange r) {
        return Span{pairs_.withinStart[r.first], pairs_.withinStart[r.last]};
    };
    const auto crossSlice = [this](BlockRange r) {
        return Span{pairs_.crossStart[r.first], pairs_.crossStart[r.last]};
    };
    const auto wallSlice = [this](BlockRange r) {
        return Span{wallContacts_.blockStart[r.first], wallContacts_.blockStart[r.last]};
    };
    BlockExchange& x = exchange_;
    x.clearFields();
    x.add(pairs_.withinSpring.data(), withinSlice);
    x.add(pairs_.withinTouching.data(), withinSlice);
    x.add(pairs_.crossSpring.data(), crossSlice);
    x.add(pairs_.crossTouching.data(), crossSlice);
    x.add(wallContacts_.contacts.data(), wallSlice);
    if (contactsRecorded_) {
        x.add(crossForces_.data(), crossSlice);
        x.add(withinForce_.data(), withinSlice);
        x.add(wallContactForce_.data(), wallSlice);
    }
    if (blocks > 0) x.run(*ranks_, rankShares_);
    contactsShared_ = true;
}

void Simulation::requireSharedState(const char* what) const {
    if (!contactsShared_ || !particlesShared_)
        throw std::logic_error(
            fmt::format("Simulation::{} needs the particles and contacts of every rank: "
                        "call shareState() on every rank first",
                        what));
}

// The step's statistics from the blocks', in block order: the same sums and maxima whatever
// the thread count.
void Simulation::sumBlockStatistics() {
    std::vector<WallLoad> loads = std::move(stats_.wallLoads);  // keeps its memory
    stats_ = StepStatistics{};
    stats_.wallLoads = std::move(loads);
    for (const BlockStats& st : blockStats_) {
        stats_.pairContacts += st.pairContacts;
        stats_.wallContacts += st.wallContacts;
        stats_.insideWalls += st.inside;
        stats_.maxPairOverlap.offer(st.pair.ratio, st.pair.slot, st.pair.other);
        stats_.maxWallOverlap.offer(st.wall.ratio, st.wall.slot, st.wall.other);
    }
    stats_.maxOverlapRatio = std::max(stats_.maxPairOverlap.ratio, stats_.maxWallOverlap.ratio);
    const std::size_t walls = walls_.size();
    stats_.wallLoads.assign(walls, WallLoad{});
    for (std::size_t b = 0; b < blockStats_.size(); ++b)
        for (std::size_t w = 0; w < walls; ++w) {
            stats_.wallLoads[w].force += blockWallLoads_[b * walls + w].force;
            stats_.wallLoads[w].torque += blockWallLoads_[b * walls + w].torque;
        }
}

template <typename Add>
void Simulation::forEachCrossForceOn(std::uint32_t b, const Add& add) const {
    const std::uint32_t* const incidence = pairs_.incidence.data();
    const CrossForce* const crossIn = crossForces_.data();
    const PairContact* const cross = pairs_.cross.data();
    const std::uint8_t* const touching = pairs_.crossTouching.data();
    const std::uint32_t end = pairs_.incidenceStart[b + 1];
    for (std::uint32_t e = pairs_.incidenceStart[b]; e < end; ++e) {
        const std::uint32_t entry = incidence[e];
        if (!touching[entry >> 1]) continue;  // no force: skipping it changes no sum
        const CrossForce& cf = crossIn[entry >> 1];
        const PairContact c = cross[entry >> 1];
        if (entry & 1u)
            add(c.j, -cf.force, cf.torqueJ);
        else
            add(c.i, cf.force, cf.torqueI);
    }
}

void Simulation::addCrossForces(std::uint32_t b) const {
    // Pass 2 of a force evaluation, for block b: the cross pairs touching it, in ascending pair
    // order, so every particle sums its forces in the same order whichever block owns a pair.
    Vec3* const force = particles_.force.data();
    Vec3* const torque = particles_.torque.data();
    forEachCrossForceOn(b, [=](std::uint32_t k, const Vec3& f, const Vec3& t) {
        force[k] += f;
        torque[k] += t;
    });
}

void Simulation::kickAndDrift() {
    Particles& P = particles_;
    const double half = 0.5 * dt_, dt = dt_;
    const std::uint32_t n = static_cast<std::uint32_t>(P.size());
    const std::uint32_t blocks = blockCountOf(n);
    const bool haveReference = referencePositions_.size() == n;
    const bool pending = kickPending_;
    const bool cross = crossPending_;
    kickPending_ = false;
    crossPending_ = false;
    KickArrays a;
    a.x = P.position.data();
    a.v = P.velocity.data();
    a.w = P.angularVelocity.data();
    a.f = P.force.data();
    a.t = P.torque.data();
    a.invMass = P.invMass.data();
    a.invInertia = P.invInertia.data();
    a.reference = haveReference ? referencePositions_.data() : nullptr;
    a.lo = domainMin_, a.hi = domainMax_;
    a.half = half, a.dt = dt, a.pending = pending;
    // Max displacement since the last rebuild, and whether anyone left the domain, per block:
    // a max and an "or" are exact in any order, so their reduction is deterministic. On ranks,
    // each moves its own blocks' particles (the others' are shared when someone needs them).
    drift_.assign(blocks, BlockDrift{});
    BlockDrift* const drift = drift_.data();
    const BlockRange own = ranks_->size() == 1 || blocks == 0
                               ? BlockRange{0, blocks}
                               : rankShares_[static_cast<std::size_t>(ranks_->rank())];
    if (ranks_->size() > 1) particlesShared_ = false;
    const std::uint32_t firstOwn = own.first;
    const auto busyStart = std::chrono::steady_clock::now();
    scheduler_.run(own.last - own.first, [=](std::uint32_t ownBlock) {
        const std::uint32_t b = firstOwn + ownBlock;
        // The last force evaluation's second pass, fused into this one: the block's forces are
        // complete before its particles are kicked, and they are still in the cache.
        if (cross) addCrossForces(b);
        const std::uint32_t first = b * kBlockSize;
        drift[b] = kickAndDriftBlock(a, first, std::min<std::uint32_t>(first + kBlockSize, n));
    });
    balance_.addBusySeconds(secondsSince(busyStart));
    BlockDrift total;
    for (const BlockDrift& d : drift_) {
        total.maxDisplacement2 = std::max(total.maxDisplacement2, d.maxDisplacement2);
        total.anyOutside = total.anyOutside || d.anyOutside;
    }
    maxDisplacement_ = std::sqrt(total.maxDisplacement2);
    anyOutside_ = total.anyOutside;
}

void Simulation::finishKick() const {
    if (!kickPending_ && !crossPending_) return;
    Particles& P = particles_;
    const double half = 0.5 * dt_;
    const bool kick = kickPending_, cross = crossPending_;
    arena_->execute([&] {
        scheduler_.run(blockCountOf(P.size()), [&](std::uint32_t b) {
            if (cross) addCrossForces(b);
            if (!kick) return;
            const std::uint32_t first = b * kBlockSize;
            const std::uint32_t last = std::min<std::uint32_t>(first + kBlockSize, P.size());
            for (std::uint32_t k = first; k < last; ++k) {
                P.velocity[k] += (half * P.invMass[k]) * P.force[k];
                P.angularVelocity[k] += (half * P.invInertia[k]) * P.torque[k];
            }
        });
    });
    kickPending_ = false;
    crossPending_ = false;
}

Simulation::ContactState Simulation::contactState() const {
    requireSharedState("contactState");
    const Particles& P = particles();  // completes the forces of the cross pairs
    ContactState out;
    out.force.resize(P.size());
    out.coordination.assign(P.size(), 0u);
    for (std::size_t k = 0; k < P.size(); ++k) out.force[k] = P.force[k] - P.mass[k] * gravity_;
    auto countPairs = [&](const std::vector<PairContact>& list,
                          const std::vector<std::uint8_t>& touching) {
        for (std::size_t p = 0; p < list.size(); ++p)
            if (touching[p]) ++out.coordination[list[p].i], ++out.coordination[list[p].j];
    };
    countPairs(pairs_.within, pairs_.withinTouching);
    countPairs(pairs_.cross, pairs_.crossTouching);
    // The force pass flags the wall contacts it gave a force (JKR ones past δ = 0 included).
    for (const WallContact& c : wallContacts_.contacts)
        if (c.touching) ++out.coordination[c.particle];
    return out;
}

std::vector<Simulation::WallContactLoad> Simulation::wallContactLoads(std::size_t w) const {
    requireSharedState("wallContactLoads");
    const Particles& P = particles();
    std::vector<WallContactLoad> out;
    const WallKinematics& kin = wallNow_[w];
    for (std::size_t k = 0; k < wallContacts_.contacts.size(); ++k) {
        const WallContact& c = wallContacts_.contacts[k];
        // The force pass flagged the contacts it gave a force, at these positions and poses.
        if (c.wall != w || !c.touching) continue;
        const std::uint32_t i = c.particle;
        const double r = P.radius[i];
        WallSample s;
        WallCell cell = wallContacts_.cells[k];
        if (!walls_[w].shape.sample(kin.pose.toWall(P.position[i]), cell, s)) continue;
        const double gradNorm = s.gradient.norm();
        // As wallForces(), on a copy of the spring.
        const Vec3 n = kin.pose.rotation * (s.gradient * (1.0 / gradNorm));
        const double overlap = r - s.phi, a = r - 0.5 * overlap;
        const Vec3 point = P.position[i] - a * n;
        const Vec3 vRel =
            P.velocity[i] - (a * P.angularVelocity[i]).cross(n) - kin.velocityAt(point);
        Vec3 spring = c.spring;
        const ContactForce cf =
            evaluateContact(walls_[w].laws[P.material[i]], P.mass[i], n, overlap, vRel,
                            P.angularVelocity[i], r, overlap * (2.0 * r - overlap), dt_, spring);
        out.push_back({point, -cf.force, n});
    }
    return out;
}

std::optional<ContactList> Simulation::contacts() const {
    if (!contactsRecorded_) return std::nullopt;
    requireSharedState("contacts");
    const Particles& P = particles();  // completes the cross pairs (their buffer is read below)
    ContactList out;
    auto addPairs = [&](const std::vector<PairContact>& list,
                        const std::vector<std::uint8_t>& touching, auto&& forceOf) {
        for (std::size_t p = 0; p < list.size(); ++p) {
            if (!touching[p]) continue;
            const std::uint32_t i = list[p].i, j = list[p].j;
            const Vec3 d = P.position[i] - P.position[j];
            const double dist = d.norm();
            out.pairs.push_back({i, j, forceOf(p), d / dist, P.radius[i] + P.radius[j] - dist});
        }
    };
    addPairs(pairs_.within, pairs_.withinTouching, [&](std::size_t p) { return withinForce_[p]; });
    addPairs(pairs_.cross, pairs_.crossTouching,
             [&](std::size_t p) { return crossForces_[p].force; });
    for (std::size_t k = 0; k < wallContacts_.contacts.size(); ++k) {
        const WallContact& c = wallContacts_.contacts[k];
        if (!c.touching) continue;
        const WallContactForce& f = wallContactForce_[k];
        const Vec3 point =
            P.position[c.particle] - (P.radius[c.particle] - 0.5 * f.overlap) * f.normal;
        out.walls.push_back({c.particle, c.wall, f.force, point, f.normal, f.overlap});
    }
    return out;
}

Simulation::ParticleAt Simulation::particleAt(std::uint32_t slot) const {
    if (particlesShared_) return localParticleAt(slot);
    // The particle's own rank holds its current state: it gives it to every rank.
    const std::size_t holder = rankHolding(slot);
    std::vector<char> out, all;
    std::vector<std::size_t> counts(rankShares_.size(), 0);
    counts[holder] = sizeof(ParticleAt);
    if (holder == static_cast<std::size_t>(ranks_->rank())) {
        const ParticleAt p = localParticleAt(slot);
        out.resize(sizeof p);
        std::memcpy(out.data(), &p, sizeof p);
    }
    ranks_->allGather(out, all, counts);
    SDFDEM_ASSERT(all.size() == sizeof(ParticleAt), "exactly one rank owns each block");
    ParticleAt p;
    std::memcpy(static_cast<void*>(&p), all.data(), sizeof p);
    return p;
}

Simulation::ParticleAt Simulation::maxOverlapParticle(bool wall) const {
    const std::uint32_t slot = wall ? stats_.maxWallOverlap.slot : stats_.maxPairOverlap.slot;
    if (slot == OverlapExtreme::kNoSlot) return {};
    if (ranks_->size() == 1 || particlesShared_) return localParticleAt(slot);
    return rankOverlapParticles_[2 * rankHolding(slot) + (wall ? 1 : 0)];
}

std::size_t Simulation::rankHolding(std::uint32_t slot) const {
    const std::uint32_t block = slot / kBlockSize;
    for (std::size_t r = 0; r < rankShares_.size(); ++r)
        if (block >= rankShares_[r].first && block < rankShares_[r].last) return r;
    SDFDEM_ASSERT(false, "every block is some rank's");
    return 0;
}

Simulation::ParticleAt Simulation::localParticleAt(std::uint32_t slot) const {
    const Particles& P = particles_;
    if (!kickPending_) return {P.id[slot], P.position[slot], P.velocity[slot]};
    Vec3 f = P.force[slot];
    if (crossPending_)
        forEachCrossForceOn(slot / kBlockSize, [&](std::uint32_t k, const Vec3& fk, const Vec3&) {
            if (k == slot) f += fk;
        });
    return halfKickedParticleAt(slot, f);
}

Simulation::ParticleAt Simulation::halfKickedParticleAt(std::uint32_t slot, const Vec3& f) const {
    // The same operations finishKick() would do for this particle: the same bits.
    const Particles& P = particles_;
    Vec3 v = P.velocity[slot];
    v += (0.5 * dt_ * P.invMass[slot]) * f;
    return {P.id[slot], P.position[slot], v};
}

std::uint32_t Simulation::firstNonFinite(std::uint32_t first, std::uint32_t last) const {
    // Only a block whose drift found a particle outside can hold a non-finite one (outsideBox).
    const std::size_t n = particles_.size();
    for (std::uint32_t b = first; b < last; ++b) {
        if (!drift_[b].anyOutside) continue;
        const std::size_t end = std::min(n, (std::size_t{b} + 1) * kBlockSize);
        for (std::size_t k = std::size_t{b} * kBlockSize; k < end; ++k)
            if (!particles_.position[k].allFinite()) return static_cast<std::uint32_t>(k);
    }
    return ~0u;
}

void Simulation::requireFinitePositions() const {
    const std::uint32_t k = firstNonFinite(0, static_cast<std::uint32_t>(drift_.size()));
    if (k == ~0u) return;
    const Vec3& x = particles_.position[k];
    throw NonFiniteState(
        fmt::format("step {} (t = {:.6g} s): particle {} has the non-finite position "
                    "({}, {}, {}); the run became unstable",
                    step_, time_, particles_.id[k], x.x(), x.y(), x.z()),
        "the time step is too large for the contacts, or a value of the scenario is "
        "not physical: check time_step against the contact time, the stiffness and the "
        "materials");
}

std::uint32_t Simulation::agreeOnDrift() const {
    // Two particles approach by at most twice the largest displacement; a particle and a
    // wall by the particle's displacement plus the wall's.
    std::uint32_t bits = 0;
    if (2.0 * maxDisplacement_ > skin_ || maxDisplacement_ + wallDisplacementSinceRebuild() > skin_)
        bits |= 1u;
    if (anyOutside_) bits |= 2u;
    if (stopWished_) bits |= 8u;  // askToStop: carried here, not in a collective of its own
    if (ranks_->size() == 1) return bits;
    // On ranks each knows its own blocks' drift: the step's answer is the "or" of all.
    if (anyOutside_) {
        const BlockRange own = rankShares_[static_cast<std::size_t>(ranks_->rank())];
        if (firstNonFinite(own.first, own.last) != ~0u) bits |= 4u;
    }
    return ranks_->bitwiseOr(bits);
}

void Simulation::removeLost() {
    takeHistory();
    std::vector<char> keep(particles_.size(), 1);
    for (std::size_t k = 0; k < particles_.size(); ++k) {
        if (!outsideBox(particles_.position[k], domainMin_, domainMax_)) continue;
        keep[k] = 0;
        lost_.push_back({particles_.id[k], time_, particles_.position[k]});
    }
    particles_.compact(keep);
}

void Simulation::step() {
    arena_->execute([&] {
        kickAndDrift();
        ++step_;
        time_ = static_cast<double>(step_) * dt_;
        for (std::size_t w = 0; w < walls_.size(); ++w) wallNow_[w] = walls_[w].motion.at(time_);
        const std::uint32_t drift = agreeOnDrift();
        anyOutside_ = (drift & 2u) != 0;
        stopAgreed_ = (drift & 8u) != 0;
        if (drift & 4u) shareState();  // every rank reports the same particle
        if (anyOutside_) requireFinitePositions();
        bool mustRebuild = (drift & 1u) != 0;
        const std::size_t before = particles_.size();
        if (insertionDueBy(time_ + 0.5 * dt_)) {
            shareState();  // the new particles must miss every rank's
            insertDue(time_ + 0.5 * dt_);
        }
        if (particles_.size() != before) mustRebuild = true;
        // A particle that left the domain is removed at the next rebuild, not at once: it was
        // inside at the last one and has moved no more than half the skin and one step since,
        // so it is at most that far beyond the domain's face. Removing it at once forced a
        // rebuild at every step a particle left (a silo or a heap loses some at nearly every
        // step). One that creeps out slowly (or comes to rest outside, on a wall beyond the
        // domain) is removed once the lists are kMaxStepsOutside old.
        if (anyOutside_ && time_ - rebuildTime_ > (kMaxStepsOutside - 0.5) * dt_)
            mustRebuild = true;
        // The ranks compare their busy times now and then; a rebuild cuts by the speeds
        // measured, and between rebuilds the ranks cut again when they wait for one another.
        const bool cutAgain = ranks_->size() > 1 && balance_.checkDue(step_) && speedsCallForACut();
        if (mustRebuild) {
            shareState();  // the new lists and cut are made from every rank's particles
            if (anyOutside_) removeLost();
            const int every = std::max(1, scenario_.simulation.reorderEvery);
            rebuildNow((rebuilds_ % static_cast<std::uint64_t>(every)) == 0);
        } else if (cutAgain) {
            const auto cutStart = std::chrono::steady_clock::now();
            shareState();  // blocks change ranks: every rank takes them as they are now
            shareBlocks();
            balance_.countCut(secondsSince(cutStart));
        } else if (ranks_->size() > 1) {
            // computeForces() finishes it, after what reads no ghost.
            halo_.startKinematics(*ranks_, particles_.position.data(), particles_.velocity.data(),
                                  particles_.angularVelocity.data());
        }
        computeForces();
        kickPending_ = true;
    });
}

void Simulation::setWallMotion(std::size_t w, const MotionSpec& motion) {
    walls_[w].motion = WallMotion(scenario_.walls[w].pose, motion);
    wallNow_[w] = walls_[w].motion.at(time_);
}

SimulationState Simulation::state() const {
    requireSharedState("state");
    finishKick();
    SimulationState s;
    s.time = time_;
    s.step = step_;
    s.nextId = nextId_;
    s.rebuilds = rebuilds_;
    s.rebuildTime = rebuildTime_;
    s.particles = particles_;
    s.referencePositions = referencePositions_;
    s.pairHistory = pairs_.history(particles_.id);
    s.wallHistory = wallContacts_.history(particles_.id);
    s.insertionDone = insertionDone_;
    s.streams = streams_;
    s.lost = lost_;
    return s;
}

void Simulation::restore(const SimulationState& s) {
    arena_->execute([&] {
        time_ = s.time;
        step_ = s.step;
        nextId_ = s.nextId;
        rebuilds_ = s.rebuilds;
        rebuildTime_ = s.rebuildTime;
        particles_ = s.particles;
        particlesShared_ = true;
        kickPending_ = false;
        crossPending_ = false;
        insertionDone_ = s.insertionDone;
        streams_ = s.streams;
        streams_.resize(insertionDone_.size());
        lost_ = s.lost;
        for (std::size_t w = 0; w < walls_.size(); ++w) {
            wallNow_[w] = walls_[w].motion.at(time_);
            wallAtRebuild_[w] = walls_[w].motion.at(rebuildTime_);
        }
        // The lists are rebuilt from the positions of the last rebuild, in the same slot order,
        // so they are the lists the interrupted run had; the springs are the current ones.
        pendingPairHistory_ = s.pairHistory;
        pendingWallHistory_ = s.wallHistory;
        historyTaken_ = true;
        rebuild(false, &s.referencePositions);
        contactsRecorded_ = false;  // the state holds no contact forces
        // Statistics of the state's last force evaluation are not stored; recompute them
        // without touching forces or springs is not possible cheaply, so they start at zero.
        stats_ = StepStatistics{};
    });
}

std::string Simulation::stateHash() const {
    requireSharedState("stateHash");
    finishKick();
    std::vector<std::uint32_t> order(particles_.size());
    for (std::uint32_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return particles_.id[a] < particles_.id[b];
    });
    std::string bytes;
    auto put = [&](const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); };
    put(&time_, sizeof time_);
    for (std::uint32_t k : order) {
        put(&particles_.id[k], sizeof(std::uint64_t));
        put(particles_.position[k].data(), 3 * sizeof(double));
        put(particles_.velocity[k].data(), 3 * sizeof(double));
        put(particles_.angularVelocity[k].data(), 3 * sizeof(double));
    }
    // The non-zero springs alone: the hash is defined over them (whether a contact without a
    // spring touches shows in the next step's positions).
    for (const PairHistory& h : pairs_.history(particles_.id)) {
        if (h.spring.squaredNorm() == 0.0) continue;
        put(&h.idLow, sizeof h.idLow);
        put(&h.idHigh, sizeof h.idHigh);
        put(h.spring.data(), 3 * sizeof(double));
    }
    for (const WallHistory& h : wallContacts_.history(particles_.id)) {
        if (h.spring.squaredNorm() == 0.0) continue;
        put(&h.id, sizeof h.id);
        put(&h.wall, sizeof h.wall);
        put(h.spring.data(), 3 * sizeof(double));
    }
    return sha256Hex(bytes);
}

}  // namespace sdfdem
