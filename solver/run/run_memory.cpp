#include "solver/run/run_memory.h"

#include <cmath>
#include <exception>
#include <filesystem>
#include <limits>
#include <system_error>

#include "sdfgrid/grid_io.h"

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

namespace {

/// What a wall's grid takes in memory: the size OpenVDB recorded when it wrote it (the tree's
/// values and nodes, which NanoVDB's layout of the same tree matches within a few %), or, for a
/// grid without that record or a file that cannot be listed, the file's size.
double gridMemoryBytes(const WallSpec& wall) {
    try {
        for (const GridListing& g : listGrids(wall.gridFile))
            if ((wall.gridName.empty() || g.name == wall.gridName) && g.memoryBytes > 0)
                return static_cast<double>(g.memoryBytes);
    } catch (const std::exception&) {
        // the run reports what is wrong with the file when it loads it
    }
    std::error_code ec;
    const auto size = std::filesystem::file_size(wall.gridFile, ec);
    return ec ? 0.0 : static_cast<double>(size);
}

}  // namespace

RunMemory estimateRunMemory(const Scenario& scenario) {
    RunMemory m;
    for (const InsertionSpec& ins : scenario.insertions) {
        double density = 0.0;
        for (const MaterialSpec& mat : scenario.materials)
            if (mat.name == ins.material) density = mat.density;
        m.particles += expectedParticleCount(ins, density);
    }
    m.particleBytes = m.particles * kBytesPerParticle;
    for (const WallSpec& w : scenario.walls)
        if (w.kind == WallSpec::Kind::Grid) m.gridBytes += gridMemoryBytes(w);
    return m;
}

}  // namespace sdfdem
