// Fields of a die fill for pictures and for analysis in HDF5 (diefill.h5):
//
// - the PIV-like velocity field: particles within two mean diameters of the shoe's front wall
//   (its inner face at y = shoe_inner min y, the wall a camera looks through in experiments),
//   their velocities relative to the shoe binned on a 2-D grid (x, z) in the shoe frame, as a
//   particle image velocimetry system would see them;
// - the fill maps at the end: the local packing fraction in the die, solid volume over free
//   volume per bin, seen from the top (columns in x, y) and in a cut through y = 0 (x, z, a
//   slab two diameters thick). Where the die stayed empty (gear tooth roots, the bushing's ring)
//   shows as low values; and the load the powder puts on the die's floor, force per area.
#pragma once

#include <vector>

#include "solver/diefill/die_fill.h"

namespace sdfdem {

/// Values on a regular 2-D grid, row-major: value[row · nu + col], u horizontal, v vertical.
struct Field2 {
    int nu = 0, nv = 0;
    double u0 = 0, v0 = 0, du = 0, dv = 0;  ///< lower-left corner and bin size, m
    std::vector<double> value;              ///< NaN where there is nothing to show
    double at(int col, int row) const { return value[static_cast<std::size_t>(row) * nu + col]; }
};

struct VelocityField {
    double time = 0.0;
    Field2 u, w;   ///< mean velocity along x and z relative to the shoe, m/s
    Field2 count;  ///< particles per bin
};

/// @param bin  bin size (m), e.g. one mean diameter
VelocityField frontVelocityField(const DieFill& fill, const Simulation& sim, double bin);

struct FillMaps {
    Field2 top;  ///< u = x, v = y: packing fraction of each column of the cavity
    Field2 cut;  ///< u = x, v = z: packing fraction in the slab |y| < d̄ around y = 0
    /// u = x, v = y: the load on the die's floor, Pa: the downward force of the contacts on
    /// floor-like faces of the die (normal within 25° of +z, deeper than a diameter below the
    /// table top) per bin area
    Field2 floorLoad;
};

/// @param bin  bin size (m)
FillMaps computeFillMaps(const DieFill& fill, const Simulation& sim, double bin);

/// Mean particle diameter (m).
double meanDiameter(const Particles& p);

}  // namespace sdfdem
