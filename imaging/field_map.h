// Maps of a scalar field on a regular 2-D grid with physical axes: die fill maps (local
// packing fraction, top view and cut view) and PIV-like velocity fields (speed as colour, the
// in-plane velocity as arrows). Cells are drawn as flat blocks, no smoothing, so what is shown
// is what was binned; cells without data (NaN) are light grey and the notes say so. u and v
// have the same scale, so shapes are true.
//
// Example (a packing-fraction map of a die, binned in metres, labelled in mm):
//   ScalarField2D f;
//   f.nu = 64;  f.nv = 32;
//   f.u0 = -8e-3;  f.u1 = 8e-3;  f.v0 = -8e-3;  f.v1 = 0;
//   f.values = fractions;                       // f.values[j * f.nu + i], j = 0 at the bottom
//   FieldMapSpec spec;
//   spec.title = "Cylinder die, cut view at y = 0";
//   spec.uLabel = "x (mm)";  spec.vLabel = "z (mm)";  spec.labelScale = 1e3;
//   spec.valueLabel = "packing fraction";
//   spec.valueMin = 0.0;  spec.valueMax = 0.7;
//   writeFieldMapPng(spec, f, {}, "out/diefill_cylinder/images/fill_cut.png");
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "imaging/canvas.h"
#include "imaging/colormap.h"

namespace sdfdem {

/// Values on nu × nv cells covering [u0, u1] × [v0, v1] (world units).
struct ScalarField2D {
    int nu = 0, nv = 0;
    double u0 = 0, u1 = 1, v0 = 0, v1 = 1;
    /// Row-major from the bottom row: values[j * nu + i] is the cell with u in
    /// [u0 + i Δu, u0 + (i+1) Δu) and v in [v0 + j Δv, v0 + (j+1) Δv). NaN: no data.
    std::vector<double> values;
};

/// A vector drawn over a map, centred on (u, v) (world), with components (du, dv) in the
/// units of FieldMapSpec::arrowUnit (e.g. a velocity in m/s).
struct Arrow {
    double u = 0, v = 0;
    double du = 0, dv = 0;
};

struct FieldMapSpec {
    std::string title;
    std::string uLabel, vLabel;  ///< with units, e.g. "x (mm)"
    double labelScale = 1.0;     ///< tick labels show world × labelScale (1e3: m shown as mm)
    std::string valueLabel;      ///< the colour bar's label with its unit
    ColourMap map = ColourMap::viridis();
    /// The colour range; each one not given is the data's minimum or maximum.
    std::optional<double> valueMin, valueMax;
    int maxWidth = 720, maxHeight = 560;  ///< the map area fits in this many pixels
    /// World length of an arrow per unit of (du, dv); 0: the longest arrow spans 0.9 of the
    /// mean spacing of the arrows (√(map area / arrow count): a cell, for one arrow per cell).
    double arrowScale = 0;
    std::string arrowUnit;           ///< for the arrow key under the map, e.g. "m/s"
    Rgb arrowColour = kWhite;        ///< drawn with a dark edge so it reads on any colour
    std::vector<std::string> notes;  ///< extra lines under the map
};

/// The finished picture: map, axes, colour bar, arrows, arrow key, notes.
Canvas renderFieldMap(const FieldMapSpec& spec, const ScalarField2D& field,
                      const std::vector<Arrow>& arrows = {});

/// renderFieldMap written atomically as a PNG.
void writeFieldMapPng(const FieldMapSpec& spec, const ScalarField2D& field,
                      const std::vector<Arrow>& arrows, const std::filesystem::path& path);

}  // namespace sdfdem
