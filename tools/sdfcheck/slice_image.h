// PNG pictures of a grid's slices: φ in a diverging colour map (blue solid, red free space,
// white at the surface), the zero contour in black, the voxels whose error against the mesh
// exceeds the tolerance overlaid (green; sign errors magenta), a colour bar in millimetres,
// axis ranges and the slice's coordinate. Text is set with stb_truetype in DejaVu Sans; the
// PNG is written with stb_image_write into an AtomicFile that the caller commits with the
// run's other outputs.
//
// Example:
//   SliceSpec s = parseSlice("z=12mm");
//   AtomicFile png("slices/die_z12mm.png");
//   writeSlicePng(wall, s, &comparison, 1e-3 * voxel, png);
//   png.commit();
#pragma once

#include <filesystem>
#include <string>

#include "core/atomic_file.h"
#include "sdfgrid/grid_validation.h"

namespace sdfdem {

struct MeshComparison;

struct SliceSpec {
    int axis = 2;          ///< 0 x, 1 y, 2 z
    double positionM = 0;  ///< world coordinate of the plane
    std::string text;      ///< as given, e.g. "z=0.012"
};

/// "z=0.012" (metres) or "x=-3.5mm"; throws UsageError naming --slice.
SliceSpec parseSlice(const std::string& text);

/// A file name for the slice: <grid>_<axis><position in mm>mm.png.
std::string sliceFileName(const std::string& gridName, const SliceSpec& slice);

/// @param comparison  may be null; then no error overlay
/// @param toleranceM  the distance tolerance of the overlay
void writeSlicePng(const WallGrid& wall, const SliceSpec& slice, const MeshComparison* comparison,
                   double toleranceM, AtomicFile& out);

}  // namespace sdfdem
