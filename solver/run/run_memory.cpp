#include "solver/run/run_memory.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

namespace sdfdem {

namespace {

double meanDiameter(const DiameterSpec& d) {
    switch (d.distribution) {
        case DiameterSpec::Distribution::Fixed:
            return d.value;
        case DiameterSpec::Distribution::Uniform:
            return 0.5 * (d.min + d.max);
        default:
            return d.mean;
    }
}

}  // namespace

double expectedParticleCount(const InsertionSpec& spec, double density) {
    switch (spec.pattern) {
        case InsertionSpec::Pattern::List:
            return static_cast<double>(spec.positions.size());
        case InsertionSpec::Pattern::Lattice: {
            // Points lo + (i + ½) s along each axis: floor(L / s) + 1 of them at most.
            double n = 1.0;
            for (int a = 0; a < 3; ++a)
                n *= std::floor((spec.regionMax[a] - spec.regionMin[a]) / spec.latticeSpacing) + 1;
            return n;
        }
        case InsertionSpec::Pattern::Random:
        case InsertionSpec::Pattern::Stream:
            break;
    }
    if (spec.count > 0) return static_cast<double>(spec.count);
    const double d = meanDiameter(spec.diameter);
    const double sphere = M_PI / 6.0 * d * d * d;
    if (spec.pattern == InsertionSpec::Pattern::Stream) {
        // All it may pour: the total mass, or its rate until the stop, whichever is less.
        double n = std::numeric_limits<double>::infinity();
        if (spec.totalMass > 0.0) n = spec.totalMass / (density * sphere);
        const double duration = spec.stop - spec.time;
        if (spec.stop > 0.0)
            n = std::min(n, spec.massRate > 0.0 ? spec.massRate * duration / (density * sphere)
                                                : spec.particleRate * duration);
        return n;
    }
    if (spec.mass > 0.0) return spec.mass / (density * sphere);
    double region = 1.0;
    for (int a = 0; a < 3; ++a) region *= spec.regionMax[a] - spec.regionMin[a];
    return spec.volumeFraction * region / sphere;
}

RunMemory estimateRunMemory(const Scenario& scenario) {
    RunMemory m;
    for (const InsertionSpec& ins : scenario.insertions) {
        double density = 0.0;
        for (const MaterialSpec& mat : scenario.materials)
            if (mat.name == ins.material) density = mat.density;
        m.particles += expectedParticleCount(ins, density);
    }
    m.bytes = m.particles * kBytesPerParticle;
    for (const WallSpec& w : scenario.walls) {
        std::error_code ec;
        const auto size =
            w.kind == WallSpec::Kind::Grid ? std::filesystem::file_size(w.gridFile, ec) : 0;
        if (!ec) m.bytes += static_cast<double>(size);
    }
    return m;
}

}  // namespace sdfdem
