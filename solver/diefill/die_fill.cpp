#include "solver/diefill/die_fill.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.h"

namespace sdfdem {

namespace {

Vec3 toVec(const Vec3Spec& v) {
    return Vec3(v[0], v[1], v[2]);
}

std::size_t wallIndex(const Simulation& sim, const std::string& name) {
    for (std::size_t w = 0; w < sim.walls().size(); ++w)
        if (sim.walls()[w].name == name) return w;
    SDFDEM_ASSERT(false, "the scenario parser checked the [die_fill] wall names");
    return 0;
}

}  // namespace

double sphereFractionInBox(const Vec3& c, double r, const Vec3& lo, const Vec3& hi) {
    // Fraction of a ball's volume below the plane x = p: with h = clamp(p − (c − r), 0, 2r) the
    // cap holds V = π h² (3r − h)/3, i.e. the fraction h² (3r − h) / (4 r³).
    auto below = [r](double p, double centre) {
        const double h = std::clamp(p - (centre - r), 0.0, 2.0 * r);
        return h * h * (3.0 * r - h) / (4.0 * r * r * r);
    };
    double f = 1.0;
    for (int a = 0; a < 3; ++a) f *= below(hi[a], c[a]) - below(lo[a], c[a]);
    return f;
}

const char* phaseName(DieFillPhase phase) {
    switch (phase) {
        case DieFillPhase::Settle:
            return "settle";
        case DieFillPhase::Stroke:
            return "stroke";
        case DieFillPhase::Rest:
            return "rest";
        case DieFillPhase::Done:
            return "done";
    }
    return "?";
}

double integrateFreeVolume(const WallShape& die, const RigidPose& pose, const Vec3& boxMin,
                           const Vec3& boxMax, double top) {
    const double h = die.isPlane() ? 1e-4 : die.voxelSize();
    const Vec3 hi(boxMax.x(), boxMax.y(), std::min(boxMax.z(), top));
    const Vec3 extent = hi - boxMin;
    const std::int64_t nx = std::max<std::int64_t>(1, std::llround(extent.x() / h));
    const std::int64_t ny = std::max<std::int64_t>(1, std::llround(extent.y() / h));
    const std::int64_t nz = std::max<std::int64_t>(1, std::llround(extent.z() / h));
    const Vec3 cell(extent.x() / nx, extent.y() / ny, extent.z() / nz);
    std::vector<double> slab(static_cast<std::size_t>(nz), 0.0);
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, nz), [&](const auto& r) {
        for (std::int64_t k = r.begin(); k != r.end(); ++k) {
            double sum = 0.0;
            for (std::int64_t j = 0; j < ny; ++j)
                for (std::int64_t i = 0; i < nx; ++i) {
                    const Vec3 x = boxMin + Vec3((i + 0.5) * cell.x(), (j + 0.5) * cell.y(),
                                                 (k + 0.5) * cell.z());
                    WallSample s;
                    // Outside the grid's box there is only free space.
                    const double phi =
                        die.sample(pose.toWall(x), s) ? s.phi : std::numeric_limits<double>::max();
                    sum += std::clamp(0.5 + phi / h, 0.0, 1.0);
                }
            slab[static_cast<std::size_t>(k)] = sum;
        }
    });
    double total = 0.0;
    for (double s : slab) total += s;  // in slab order: the same sum on any thread count
    return total * cell.prod();
}

DieFill::DieFill(const Scenario& scenario, Simulation& sim) : spec_(scenario.dieFill) {
    SDFDEM_ASSERT(spec_.enabled, "a DieFill needs a [die_fill] section");
    die_ = wallIndex(sim, spec_.dieWall);
    shoe_ = wallIndex(sim, spec_.shoeWall);
    if (!spec_.punchWall.empty()) punch_ = wallIndex(sim, spec_.punchWall);
    gravity_ = toVec(scenario.simulation.gravity).norm();
    // The grid's box reaches one voxel plus the exterior band beyond the solid.
    const WallShape& table = sim.walls()[die_].shape;
    const double inset = table.isPlane() ? 0.0 : table.exteriorBand() + table.voxelSize();
    footprintMin_ = table.boundsMin() + Vec3::Constant(inset);
    footprintMax_ = table.boundsMax() - Vec3::Constant(inset);
    cavityVolume_ = integrateFreeVolume(sim.walls()[die_].shape, sim.wallKinematics(die_).pose,
                                        toVec(spec_.cavityMin), toVec(spec_.cavityMax), tableTop());
    if (!(cavityVolume_ > 0.0))
        throw UsageError(fmt::format("{}: the cavity box holds no free space of wall '{}' below "
                                     "z = {} m",
                                     spec_.where, spec_.dieWall, tableTop()),
                         "the cavity box must enclose the die's opening and reach down to its "
                         "floor, with its top at the table top");
}

bool DieFill::inDie(const Vec3& x) const {
    return x.x() >= spec_.cavityMin[0] && x.x() <= spec_.cavityMax[0] &&
           x.y() >= spec_.cavityMin[1] && x.y() <= spec_.cavityMax[1] &&
           x.z() >= spec_.cavityMin[2] && x.z() < tableTop();
}

bool DieFill::inShoe(const Vec3& x, const WallKinematics& shoe) const {
    const Vec3 q = shoe.pose.toWall(x);
    return q.x() >= spec_.shoeInnerMin[0] && q.x() <= spec_.shoeInnerMax[0] &&
           q.y() >= spec_.shoeInnerMin[1] && q.y() <= spec_.shoeInnerMax[1] && x.z() >= tableTop();
}

bool DieFill::offTable(const Vec3& x, const WallKinematics& die) const {
    const Vec3 q = die.pose.toWall(x);
    return q.x() < footprintMin_.x() || q.x() > footprintMax_.x() || q.y() < footprintMin_.y() ||
           q.y() > footprintMax_.y();
}

MassBalance DieFill::massBalance(const Simulation& sim) const {
    MassBalance b;
    const Particles& p = sim.particles();
    const WallKinematics shoe = sim.wallKinematics(shoe_);
    const WallKinematics die = sim.wallKinematics(die_);
    for (std::size_t k = 0; k < p.size(); ++k) {
        const Vec3& x = p.position[k];
        if (inDie(x)) {
            ++b.inDie;
            b.dieMass += p.mass[k];
        } else if (inShoe(x, shoe)) {
            ++b.inShoe;
            b.shoeMass += p.mass[k];
        } else if (x.z() >= tableTop()) {
            ++b.onTable;
        } else if (offTable(x, die)) {
            ++b.offTable;
        } else {
            ++b.elsewhere;  // below the table top outside the cavity: through a wall
        }
    }
    b.lost = sim.lost().size();
    b.inserted = sim.insertedCount();
    return b;
}

double DieFill::fillRatio(const Simulation& sim) const {
    if (!(state_.bulkDensity > 0.0)) return 0.0;
    return massBalance(sim).dieMass / (cavityVolume_ * state_.bulkDensity);
}

double DieFill::measureBulkDensity(const Simulation& sim) const {
    const Particles& p = sim.particles();
    const WallKinematics shoe = sim.wallKinematics(shoe_);
    double dMean = 0.0;
    std::vector<double> tops;
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (!inShoe(p.position[k], shoe)) continue;
        dMean += 2.0 * p.radius[k];
        tops.push_back(p.position[k].z() + p.radius[k]);
    }
    if (tops.empty()) return 0.0;
    dMean /= static_cast<double>(tops.size());
    // The bed surface: the 95th percentile of the particle tops (robust against a few
    // particles resting on the heap).
    std::sort(tops.begin(), tops.end());
    const double surface = tops[static_cast<std::size_t>(0.95 * (tops.size() - 1))];
    const double margin = 2.0 * dMean;
    Vec3 lo(spec_.shoeInnerMin[0] + margin, spec_.shoeInnerMin[1] + margin, tableTop() + margin);
    Vec3 hi(spec_.shoeInnerMax[0] - margin, spec_.shoeInnerMax[1] - margin, surface - margin);
    if (hi.z() - lo.z() < dMean) {
        // A bed under 5 diameters: use all of it, walls and surface included.
        lo = Vec3(spec_.shoeInnerMin[0], spec_.shoeInnerMin[1], tableTop());
        hi = Vec3(spec_.shoeInnerMax[0], spec_.shoeInnerMax[1], surface);
    }
    // Each sphere counts with the part of its volume inside the box, so that the estimate has
    // no error of order d/L from spheres cut by the box's faces (counting centres would).
    double mass = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        Vec3 q = shoe.pose.toWall(p.position[k]);
        q.z() = p.position[k].z();
        mass += p.mass[k] * sphereFractionInBox(q, p.radius[k], lo, hi);
    }
    return mass / (hi - lo).prod();
}

template <typename Select>
double DieFill::reducedKineticEnergy(const Simulation& sim, Select select) const {
    const Particles& p = sim.particles();
    double e = 0.0, m = 0.0, d = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (!select(p.position[k])) continue;
        e += 0.5 * p.mass[k] * p.velocity[k].squaredNorm() +
             0.5 / p.invInertia[k] * p.angularVelocity[k].squaredNorm();
        m += p.mass[k];
        d += 2.0 * p.radius[k];
        ++n;
    }
    if (n == 0) return 0.0;
    const double nn = static_cast<double>(n);
    return (e / nn) / ((m / nn) * gravity_ * (d / nn));
}

void DieFill::startStroke(Simulation& sim, double time) {
    MotionSpec m;
    m.type = MotionSpec::Type::Velocity;
    m.velocity = {spec_.shoeSpeed, 0.0, 0.0};
    m.start = time;
    m.stop = time + spec_.stroke / spec_.shoeSpeed;
    sim.setWallMotion(shoe_, m);
    if (punch_ == kNoPunch) return;
    // The punch follows the shoe like a cam: down by `travel` while the shoe goes from `from`
    // to `to`.
    MotionSpec down;
    down.type = MotionSpec::Type::Velocity;
    down.velocity = {0.0, 0.0,
                     -spec_.punchTravel / (spec_.punchTo - spec_.punchFrom) * spec_.shoeSpeed};
    down.start = time + spec_.punchFrom / spec_.shoeSpeed;
    down.stop = time + spec_.punchTo / spec_.shoeSpeed;
    sim.setWallMotion(punch_, down);
}

void DieFill::afterStep(Simulation& sim) {
    const double t = sim.time();
    // The kinetic-energy criteria look at every particle: test them every kCheckEvery steps,
    // not every step (the step count makes this the same after a restart).
    constexpr std::uint64_t kCheckEvery = 50;
    const bool check = sim.stepCount() % kCheckEvery == 0;
    switch (phase()) {
        case DieFillPhase::Settle: {
            // Settling starts when the pouring ends: the last insertion (a stream's last batch).
            if (!check || sim.insertionsPending() ||
                t < sim.lastInsertionTime() + spec_.minSettleTime)
                break;
            sim.shareState();  // on every rank, at the same steps
            const double ke = reducedKineticEnergy(sim, [](const Vec3&) { return true; });
            if (ke < spec_.settledKineticEnergy) {
                state_.settledTime = t;
                state_.bulkDensity = measureBulkDensity(sim);
                state_.strokeStart = t;
                startStroke(sim, t);
                state_.phase = static_cast<int>(DieFillPhase::Stroke);
            }
            break;
        }
        case DieFillPhase::Stroke:
            if (t >= state_.strokeStart + spec_.stroke / spec_.shoeSpeed)
                state_.phase = static_cast<int>(DieFillPhase::Rest);
            break;
        case DieFillPhase::Rest: {
            if (!check) break;
            sim.shareState();
            const double ke = reducedKineticEnergy(sim, [&](const Vec3& x) { return inDie(x); });
            if (ke < spec_.restKineticEnergy) {
                state_.restTime = t;
                state_.phase = static_cast<int>(DieFillPhase::Done);
            }
            break;
        }
        case DieFillPhase::Done:
            break;
    }
}

void DieFill::restore(const DieFillState& state, Simulation& sim) {
    state_ = state;
    if (state_.strokeStart >= 0.0) startStroke(sim, state_.strokeStart);
}

const char* DieFill::seriesHeader() {
    return "phase,in_die,in_shoe,on_table,off_table,elsewhere,die_mass_kg,fill_ratio,shoe_x_m";
}

std::string DieFill::seriesValues(const Simulation& sim) const {
    const MassBalance b = massBalance(sim);
    return fmt::format(
        "{},{},{},{},{},{},{:.17g},{:.17g},{:.17g}", phaseName(phase()), b.inDie, b.inShoe,
        b.onTable, b.offTable, b.elsewhere, b.dieMass,
        state_.bulkDensity > 0.0 ? b.dieMass / (cavityVolume_ * state_.bulkDensity) : 0.0,
        sim.wallKinematics(shoe_).pose.translation.x());
}

}  // namespace sdfdem
