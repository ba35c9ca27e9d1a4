#include "tools/sdfcheck/slice_image.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <openvdb/tools/Interpolation.h>

#include "core/error.h"
#include "core/length_spec.h"
#include "imaging/canvas.h"
#include "imaging/colormap.h"
#include "imaging/figure.h"
#include "imaging/png_file.h"
#include "tools/sdfcheck/mesh_comparison.h"

namespace sdfdem {

namespace {

const char* kAxisNames = "xyz";

// Where a slice's pixels are: the plane's axis a, the in-plane axes in ascending order (x
// before y before z, for a conventional picture), and the window around the active voxels.
struct SliceWindow {
    int a, first, second;
    double u0, v1;  // world of the picture's left and top edges
    double pixel;   // world length of a pixel's side
    int pw, ph;     // pixels

    // World position of pixel (x, y)'s centre; image rows run downwards.
    openvdb::Vec3d world(const SliceSpec& slice, int x, int y) const {
        openvdb::Vec3d w;
        w[a] = slice.positionM;
        w[first] = u0 + (x + 0.5) * pixel;
        w[second] = v1 - (y + 0.5) * pixel;
        return w;
    }
};

// The window over the grid's active voxels, two voxels wider on each side, two pixels per
// voxel and at most 1200 on the longer side. Throws UsageError when the plane misses the grid.
SliceWindow sliceWindow(const openvdb::FloatGrid& grid, double h, const SliceSpec& slice) {
    SliceWindow win;
    const int a = slice.axis, u = (a + 1) % 3, v = (a + 2) % 3;
    win.a = a;
    win.first = std::min(u, v);
    win.second = std::max(u, v);
    const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
    const openvdb::Vec3d lo = grid.indexToWorld(box.min()), hi = grid.indexToWorld(box.max());
    if (slice.positionM < lo[a] - h || slice.positionM > hi[a] + h) {
        throw UsageError(fmt::format("--slice {}: the plane misses the grid, whose active voxels "
                                     "span {} = {:.6g} … {:.6g} m",
                                     slice.text, kAxisNames[a], lo[a], hi[a]),
                         "choose a position inside that range");
    }
    const double u0 = lo[win.first] - 2 * h, u1 = hi[win.first] + 2 * h;
    const double v0 = lo[win.second] - 2 * h, v1 = hi[win.second] + 2 * h;
    win.u0 = u0;
    win.v1 = v1;
    win.pixel = std::max(h / 2.0, std::max(u1 - u0, v1 - v0) / 1200.0);
    win.pw = std::max(1, static_cast<int>(std::ceil((u1 - u0) / win.pixel)));
    win.ph = std::max(1, static_cast<int>(std::ceil((v1 - v0) / win.pixel)));
    return win;
}

// φ sampled at every pixel centre, drawn in `map` over ±range (non-finite values green);
// returns the samples, row-major.
std::vector<float> drawField(const openvdb::FloatGrid& grid, const SliceSpec& slice,
                             const SliceWindow& win, const ColourMap& map, double range,
                             Canvas& picture) {
    std::vector<float> field(std::size_t(win.pw) * win.ph);
    openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sampler(grid);
    for (int y = 0; y < win.ph; ++y)
        for (int x = 0; x < win.pw; ++x) {
            const float value = sampler.wsSample(win.world(slice, x, y));
            field[std::size_t(y) * win.pw + x] = value;
            picture.set(x, y,
                        std::isfinite(value) ? map.at(0.5 + 0.5 * value / range) : Rgb{0, 255, 0});
        }
    return field;
}

// The zero contour in black: pixels whose sign differs from the right or lower neighbour's.
void drawZeroContour(const std::vector<float>& field, int pw, int ph, Canvas& picture) {
    for (int y = 0; y < ph; ++y)
        for (int x = 0; x < pw; ++x) {
            const float f = field[std::size_t(y) * pw + x];
            const bool edge = (x + 1 < pw && (f < 0) != (field[std::size_t(y) * pw + x + 1] < 0)) ||
                              (y + 1 < ph && (f < 0) != (field[std::size_t(y + 1) * pw + x] < 0));
            if (edge) picture.set(x, y, kBlack);
        }
}

// The voxels of the slice's layer whose error exceeds the tolerance, green (sign errors
// magenta); returns how many were marked.
std::size_t overlayErrors(const openvdb::FloatGrid& grid, double h, const SliceSpec& slice,
                          const SliceWindow& win, const MeshComparison& comparison,
                          double toleranceM, Canvas& picture) {
    std::size_t overlaid = 0;
    const int layer = static_cast<int>(std::lround(slice.positionM / h));
    for (const auto& [ijk, error] : comparison.errors) {
        if (ijk[win.a] != layer) continue;
        const bool bad = std::abs(error) > toleranceM;
        if (!bad) continue;
        const float value = grid.tree().getValue(ijk);
        const double exact = value - error;
        const bool signError = (value < 0) != (exact < 0);
        const openvdb::Vec3d w = grid.indexToWorld(ijk);
        const int cx = static_cast<int>((w[win.first] - win.u0) / win.pixel);
        const int cy = static_cast<int>((win.v1 - w[win.second]) / win.pixel);
        const int r = std::max(1, static_cast<int>(0.5 * h / win.pixel));
        picture.fillRect(cx - r, cy - r, cx + r + 1, cy + r + 1,
                         signError ? Rgb{255, 0, 255} : Rgb{0, 200, 0}, 0.85);
        ++overlaid;
    }
    return overlaid;
}

}  // namespace

SliceSpec parseSlice(const std::string& text) {
    const auto eq = text.find('=');
    if (eq != 1 || (text[0] != 'x' && text[0] != 'y' && text[0] != 'z')) {
        throw UsageError(fmt::format("--slice '{}' is not AXIS=POSITION", text),
                         "write e.g. --slice z=0.012 (metres) or --slice x=-3.5mm");
    }
    SliceSpec s;
    s.axis = text[0] - 'x';
    s.positionM = parseLength(text.substr(2), "--slice " + text, "m").value;
    s.text = text;
    return s;
}

std::string sliceFileName(const std::string& gridName, const SliceSpec& slice) {
    std::string pos = fmt::format("{:.3f}", slice.positionM * 1e3);
    for (char& c : pos)
        if (c == '-') c = 'm';
    return fmt::format("{}_{}{}mm.png", gridName.empty() ? "grid" : gridName,
                       kAxisNames[slice.axis], pos);
}

void writeSlicePng(const WallGrid& wall, const SliceSpec& slice, const MeshComparison* comparison,
                   double toleranceM, AtomicFile& out) {
    const openvdb::FloatGrid& grid = *wall.grid;
    const double h = wall.voxelM;
    const SliceWindow win = sliceWindow(grid, h, slice);
    Canvas picture(win.pw, win.ph);
    const ColourMap map = ColourMap::rdBu();
    const double range =
        std::max(std::abs(static_cast<double>(grid.background())), wall.interiorBandM);
    const std::vector<float> field = drawField(grid, slice, win, map, range, picture);
    drawZeroContour(field, win.pw, win.ph, picture);
    const std::size_t overlaid =
        comparison ? overlayErrors(grid, h, slice, win, *comparison, toleranceM, picture) : 0;

    // The picture's edges are at u0 + pw·pixel and v1 − ph·pixel, a fraction of a pixel past
    // u1 and v0; the axes say exactly where the pixels are.
    ImageFigureSpec spec;
    spec.title = fmt::format("grid '{}'   {} = {:.4g} mm   voxel {:.4g} mm", wall.name,
                             kAxisNames[win.a], slice.positionM * 1e3, h * 1e3);
    spec.u = AxisSpec{fmt::format("{} (mm)", kAxisNames[win.first]), win.u0,
                      win.u0 + win.pw * win.pixel, false, 1e3};
    spec.v = AxisSpec{fmt::format("{} (mm)", kAxisNames[win.second]), win.v1 - win.ph * win.pixel,
                      win.v1, false, 1e3};
    ColourBarSpec bar;
    bar.map = map;
    bar.min = -range * 1e3;
    bar.max = range * 1e3;
    bar.label = "φ (mm)";
    spec.colourBar = bar;
    if (comparison)
        spec.notes.push_back(fmt::format(
            "black: φ = 0   green: |error| > {:.2g} mm   magenta: sign error   ({} voxels marked)",
            toleranceM * 1e3, overlaid));
    writePng(composeImageFigure(picture, spec).canvas, out);
}

}  // namespace sdfdem
