#include "solver/engine/insertion.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/stop_signal.h"
#include "solver/engine/portable_random.h"
#include "solver/engine/sphere_grid.h"

namespace sdfdem {

namespace {

/// A large insertion takes minutes: a stop signal (Ctrl-C) ends it at the next thousandth
/// sphere, before anything is written.
void stopIfAsked(std::uint64_t k) {
    if ((k & 1023u) == 0 && stopRequested()) throw Interrupted();
}

Vec3 toVec(const Vec3Spec& v) {
    return Vec3(v[0], v[1], v[2]);
}

}  // namespace

double drawDiameter(const DiameterSpec& d, PortableRandom& rng) {
    auto inRange = [&](double x) {
        return x > 0.0 && (d.min <= 0.0 || x >= d.min) && (d.max <= 0.0 || x <= d.max);
    };
    switch (d.distribution) {
        case DiameterSpec::Distribution::Fixed:
            return d.value;
        case DiameterSpec::Distribution::Uniform:
            return rng.uniform(d.min, d.max);
        case DiameterSpec::Distribution::Normal:
            // Truncation by rejection keeps the shape of the distribution inside [min, max].
            for (int attempt = 0; attempt < 100000; ++attempt) {
                const double x = d.mean + d.std * rng.normal();
                if (inRange(x)) return x;
            }
            break;
        case DiameterSpec::Distribution::LogNormal: {
            // Parameters of ln D from the mean and standard deviation of D itself.
            const double s2 = std::log(1.0 + (d.std * d.std) / (d.mean * d.mean));
            const double mu = std::log(d.mean) - 0.5 * s2;
            for (int attempt = 0; attempt < 100000; ++attempt) {
                const double x = std::exp(mu + std::sqrt(s2) * rng.normal());
                if (inRange(x)) return x;
            }
            break;
        }
    }
    throw UsageError(fmt::format("{}: the diameter distribution almost never falls inside "
                                 "[min, max]",
                                 d.where),
                     "widen min/max or move the mean inside them");
}

double smallestDiameter(const DiameterSpec& d) {
    switch (d.distribution) {
        case DiameterSpec::Distribution::Fixed:
            return d.value;
        case DiameterSpec::Distribution::Uniform:
            return d.min;
        default:
            if (d.min > 0.0) return d.min;
            // Untruncated: four standard deviations below the mean cover all but 3e-5.
            return std::max(d.mean - 4.0 * d.std, 0.05 * d.mean);
    }
}

double largestDiameter(const DiameterSpec& d) {
    switch (d.distribution) {
        case DiameterSpec::Distribution::Fixed:
            return d.value;
        case DiameterSpec::Distribution::Uniform:
            return d.max;
        default:
            if (d.max > 0.0) return d.max;
            return d.mean + 6.0 * d.std;
    }
}

void checkRandomInsertionFits(const InsertionSpec& spec, double density) {
    if (spec.pattern != InsertionSpec::Pattern::Random) return;  // a stream waits for room
    const double regionVolume = (toVec(spec.regionMax) - toVec(spec.regionMin)).prod();
    const double dMin = smallestDiameter(spec.diameter);
    const double leastSphere = M_PI / 6.0 * dMin * dMin * dMin;
    // The least volume the request implies: `count` spheres of the smallest diameter, or the
    // mass's volume of solid.
    double least = 0.0;
    if (spec.count > 0) least = static_cast<double>(spec.count) * leastSphere;
    if (spec.mass > 0.0) least = spec.mass / density;
    const double fraction = least / regionVolume;
    if (!(fraction > kRandomPackingLimit)) return;
    const double fitting = kRandomPackingLimit * regionVolume / leastSphere;
    throw UsageError(
        fmt::format("{}: the request fills at least {:.3g} of the region's volume ({}), more "
                    "than random placement can reach (about {})",
                    spec.where, fraction,
                    spec.count > 0
                        ? fmt::format("{} spheres of {:.4g} mm or more", spec.count, dMin * 1e3)
                        : fmt::format("{:.4g} kg of solid", spec.mass),
                    kRandomPackingLimit),
        fmt::format("ask for at most about {:.0f} spheres, enlarge the region, or use pattern = "
                    "\"lattice\"",
                    std::floor(fitting)));
}

std::vector<NewParticle> placeInsertion(const InsertionSpec& spec, std::uint64_t seed,
                                        std::size_t index, double density,
                                        const InsertionObstacles& obstacles) {
    PortableRandom rng(seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL * (index + 1));
    const double dMax = largestDiameter(spec.diameter);
    SphereGrid grid(std::max(dMax, 1e-9));
    if (obstacles.positions)
        for (std::size_t k = 0; k < obstacles.positions->size(); ++k)
            grid.add((*obstacles.positions)[k], (*obstacles.radii)[k]);
    auto freeOfWalls = [&](const Vec3& x, double r) {
        return !spec.avoidWalls || !obstacles.wallDistance || obstacles.wallDistance(x) > r;
    };

    std::vector<NewParticle> out;
    const Vec3 lo = toVec(spec.regionMin), hi = toVec(spec.regionMax);
    if (spec.pattern == InsertionSpec::Pattern::List) {
        for (const Vec3Spec& p : spec.positions)
            out.push_back({toVec(p), 0.5 * drawDiameter(spec.diameter, rng)});
        return out;
    }
    if (spec.pattern == InsertionSpec::Pattern::Lattice) {
        // Simple cubic lattice: points lo + (i + ½) s inside the region, skipping any point
        // whose sphere would overlap a wall or an existing particle.
        const double s = spec.latticeSpacing;
        const Vec3 n = ((hi - lo) / s).array().floor();
        for (std::int64_t k = 0; k <= static_cast<std::int64_t>(n.z()); ++k)
            for (std::int64_t j = 0; j <= static_cast<std::int64_t>(n.y()); ++j)
                for (std::int64_t i = 0; i <= static_cast<std::int64_t>(n.x()); ++i) {
                    const Vec3 x = lo + s * Vec3(i + 0.5, j + 0.5, k + 0.5);
                    if ((x.array() > hi.array()).any()) continue;
                    const double r = 0.5 * drawDiameter(spec.diameter, rng);
                    if (!freeOfWalls(x, r) || grid.overlaps(x, r)) continue;
                    out.push_back({x, r});
                    grid.add(x, r);
                }
        return out;
    }

    // Random sequential addition. The diameters are drawn first (count, mass or volume
    // target), then placed largest first, which fills a region more easily.
    checkRandomInsertionFits(spec, density);
    std::vector<double> diameters;
    const double regionVolume = (hi - lo).prod();
    if (spec.count > 0) {
        for (std::uint64_t k = 0; k < spec.count; ++k) {
            stopIfAsked(k);
            diameters.push_back(drawDiameter(spec.diameter, rng));
        }
    } else {
        const bool byMass = spec.mass > 0.0;
        const double target = byMass ? spec.mass : spec.volumeFraction * regionVolume;
        double total = 0.0;
        while (total < target) {
            stopIfAsked(diameters.size());
            const double d = drawDiameter(spec.diameter, rng);
            const double v = M_PI / 6.0 * d * d * d;
            total += byMass ? v * density : v;
            diameters.push_back(d);
        }
    }
    std::stable_sort(diameters.begin(), diameters.end(), std::greater<double>());
    constexpr int kAttempts = 2000;
    for (std::size_t k = 0; k < diameters.size(); ++k) {
        stopIfAsked(k);
        const double r = 0.5 * diameters[k];
        bool placed = false;
        for (int attempt = 0; attempt < kAttempts && !placed; ++attempt) {
            Vec3 x;
            for (int c = 0; c < 3; ++c) {
                if (hi[c] - lo[c] < 2.0 * r) {
                    x[c] = 0.5 * (lo[c] + hi[c]);  // thinner than the sphere: centred
                } else {
                    x[c] = rng.uniform(lo[c] + r, hi[c] - r);
                }
            }
            if (!freeOfWalls(x, r) || grid.overlaps(x, r)) continue;
            out.push_back({x, r});
            grid.add(x, r);
            placed = true;
        }
        if (!placed) {
            double placedVolume = 0.0;
            for (const auto& p : out) placedVolume += 4.0 / 3.0 * M_PI * std::pow(p.radius, 3);
            throw UsageError(
                fmt::format("{}: cannot place {} non-overlapping spheres in the region; only {} "
                            "fit at random ({:.3f} of the region's volume, {:.4g} kg){}",
                            spec.where, diameters.size(), out.size(), placedVolume / regionVolume,
                            placedVolume * density,
                            spec.avoidWalls && obstacles.wallDistance ? " outside the walls" : ""),
                fmt::format("ask for at most {} (count), enlarge the region, or use pattern = "
                            "\"lattice\"; random packing stops near a fraction of 0.3",
                            out.size()));
        }
    }
    return out;
}

}  // namespace sdfdem
