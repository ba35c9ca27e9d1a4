// Pouring by rate (stream_insertion.h).
#include "solver/engine/stream_insertion.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "solver/engine/portable_random.h"
#include "solver/engine/sphere_grid.h"

namespace sdfdem {

namespace {

Vec3 toVec(const Vec3Spec& v) {
    return Vec3(v[0], v[1], v[2]);
}

double sphereMass(double r, double density) {
    return density * 4.0 / 3.0 * M_PI * r * r * r;
}

/// The amount (kg, or particles) the rate has asked for by the end of batch b's interval.
double amountAskedFor(const InsertionSpec& spec, double interval, std::uint64_t b) {
    double duration = static_cast<double>(b + 1) * interval;
    if (spec.stop > 0.0) duration = std::min(duration, spec.stop - spec.time);
    const double rate = spec.massRate > 0.0 ? spec.massRate : spec.particleRate;
    double amount = rate * duration;
    if (spec.particleRate > 0.0) amount = std::floor(amount + 1e-9);
    return amount;
}

/// The particles near the region, for the overlap tests (the rest cannot touch a new one).
SphereGrid obstaclesNear(const InsertionSpec& spec, const InsertionObstacles& obstacles,
                         double dMax) {
    SphereGrid grid(std::max(dMax, 1e-9));
    if (!obstacles.positions) return grid;
    const Vec3 lo = toVec(spec.regionMin).array() - 2.0 * dMax;
    const Vec3 hi = toVec(spec.regionMax).array() + 2.0 * dMax;
    for (std::size_t k = 0; k < obstacles.positions->size(); ++k) {
        const Vec3& x = (*obstacles.positions)[k];
        if ((x.array() >= lo.array()).all() && (x.array() <= hi.array()).all())
            grid.add(x, (*obstacles.radii)[k]);
    }
    return grid;
}

/// A centre for a sphere of radius r, uniform in the region shrunk by r (centred along an
/// axis thinner than the sphere).
Vec3 drawCentre(const Vec3& lo, const Vec3& hi, double r, PortableRandom& rng) {
    Vec3 x;
    for (int c = 0; c < 3; ++c)
        x[c] = hi[c] - lo[c] < 2.0 * r ? 0.5 * (lo[c] + hi[c]) : rng.uniform(lo[c] + r, hi[c] - r);
    return x;
}

/// Whether the stream has poured its total mass (a stream with only a stop ends by time).
bool delivered(const InsertionSpec& spec, const StreamState& st) {
    return spec.totalMass > 0.0 && st.mass >= spec.totalMass;
}

void endStream(const InsertionSpec& spec, double interval, StreamState& st,
               const std::function<void(const std::string&)>& warn) {
    st.done = true;
    if (!warn || delivered(spec, st)) return;
    const double asked = amountAskedFor(spec, interval, st.batches - 1);
    const double got = spec.massRate > 0.0 ? st.mass : static_cast<double>(st.particles);
    if (spec.totalMass <= 0.0 && got >= asked) return;
    warn(fmt::format(
        "{}: the stream ended having poured {} particles ({:.4g} kg){}: its region "
        "was still full",
        spec.where, st.particles, st.mass,
        spec.totalMass > 0.0 ? fmt::format(" of total_mass = {:.4g} kg", spec.totalMass)
                             : fmt::format(" of the {:.4g} its rate asked for", asked)));
}

}  // namespace

double streamBatchInterval(const InsertionSpec& spec, const Vec3& gravity) {
    if (spec.batchInterval > 0.0) return spec.batchInterval;
    // The powder leaves along gravity, or along its velocity when there is no gravity.
    const Vec3 v = toVec(spec.velocity);
    const double g = gravity.norm();
    const Vec3 out = g > 0.0          ? Vec3(gravity / g)
                     : v.norm() > 0.0 ? Vec3(v / v.norm())
                                      : Vec3::Zero();
    const Vec3 extent = toVec(spec.regionMax) - toVec(spec.regionMin);
    const double h = extent.cwiseProduct(out.cwiseAbs()).sum();  // the region's depth along it
    const double v0 = v.dot(out);                                // speed out at release
    double t = 0.0;
    if (g > 0.0) {
        t = (-v0 + std::sqrt(v0 * v0 + 2.0 * g * h)) / g;  // h = v₀ t + ½ g t²
    } else if (v0 > 0.0) {
        t = h / v0;
    }
    if (!(t > 0.0) || !std::isfinite(t))
        throw UsageError(fmt::format("{}: a stream without gravity or a velocity out of its "
                                     "region needs batch_interval",
                                     spec.where),
                         "give batch_interval (s), the time between batches");
    return t;
}

double streamBatchTime(const InsertionSpec& spec, double interval, std::uint64_t b) {
    return spec.time + static_cast<double>(b) * interval;
}

std::vector<NewParticle> placeStreamBatch(const InsertionSpec& spec, double interval,
                                          std::uint64_t seed, std::size_t index, double density,
                                          const InsertionObstacles& obstacles, StreamState& st,
                                          const std::function<void(const std::string&)>& warn) {
    PortableRandom rng(seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL * (index + 1) +
                       0xD1B54A32D192ED03ULL * (st.batches + 1));
    const double dMax = largestDiameter(spec.diameter);
    SphereGrid grid = obstaclesNear(spec, obstacles, dMax);
    const Vec3 lo = toVec(spec.regionMin), hi = toVec(spec.regionMax);
    const bool byMass = spec.massRate > 0.0;
    double asked = amountAskedFor(spec, interval, st.batches);
    if (spec.totalMass > 0.0 && byMass) asked = std::min(asked, spec.totalMass);

    // Top the delivered amount up to what was asked for. A sphere that finds no room in
    // kAttempts tries ends the batch after kMisses of them: the region is full for now.
    constexpr int kAttempts = 200, kMisses = 20;
    std::vector<NewParticle> out;
    int misses = 0;
    while ((byMass ? st.mass : static_cast<double>(st.particles)) < asked && !delivered(spec, st) &&
           misses < kMisses) {
        const double r = 0.5 * drawDiameter(spec.diameter, rng);
        bool placed = false;
        for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
            const Vec3 x = drawCentre(lo, hi, r, rng);
            if (spec.avoidWalls && obstacles.wallDistance && !(obstacles.wallDistance(x) > r))
                continue;
            if (grid.overlaps(x, r)) continue;
            out.push_back({x, r});
            grid.add(x, r);
            ++st.particles;
            st.mass += sphereMass(r, density);
            placed = true;
        }
        misses = placed ? 0 : misses + 1;
    }
    st.idle = out.empty() ? st.idle + 1 : 0;
    ++st.batches;
    const bool lastBeforeStop =
        spec.stop > 0.0 && streamBatchTime(spec, interval, st.batches) >= spec.stop;
    if (delivered(spec, st) || lastBeforeStop || st.idle >= kStreamMaxIdleBatches)
        endStream(spec, interval, st, warn);
    return out;
}

}  // namespace sdfdem
