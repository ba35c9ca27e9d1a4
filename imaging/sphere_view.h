// Orthographic views of spheres, as the high-speed camera of a die-filling experiment sees the
// powder through the shoe's transparent front wall: every sphere a disc, shaded as a ball and
// coloured by a per-sphere value (speed), the nearest surface winning (a z-buffer on the depth
// coordinate), shoe and die outlines over it, a colour bar. The same rendering gives the
// silhouette mask — which parts of which pixels any sphere covers, on 4 × 4 sub-samples per
// pixel — from which the frontal projected area and the surface profile h(u) are measured the
// way they are in experiments, from the picture.
//
// Image axes are world axes ascending to the right and upwards (see ViewAxis), so tick labels
// read in world coordinates; a view along −y is therefore the mirror image of what a camera on
// the +y side sees.
//
// Example (front view of the shoe, world in metres, labelled in mm):
//   SphereSet s;                                // centres, radii and speeds of the particles
//   SphereViewSpec v;
//   v.look = ViewAxis::PlusY;                   // u = x, v = z
//   v.u0 = -0.07;  v.u1 = 0.0;  v.v0 = -0.02;  v.v1 = 0.03;
//   v.pixel = 0.05e-3;                          // 0.05 mm per pixel
//   v.valueMax = 0.5;  v.valueLabel = "speed (m/s)";
//   v.title = "diefill_gear, t = 0.25 s";  v.uLabel = "x (mm)";  v.vLabel = "z (mm)";
//   v.labelScale = 1e3;
//   v.outlines.push_back(rectangleOutline(shoeX0, 0.0, shoeX1, 0.025, kBlack));
//   SilhouetteMask mask = writeSphereViewPng(v, s, "out/images/front_0.25s.png");
//   double area = projectedArea(mask);          // m²
//   SurfaceProfile h = surfaceProfile(mask);    // h.h[i] at h.u[i], NaN over empty columns
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "imaging/canvas.h"
#include "imaging/colormap.h"

namespace sdfdem {

/// The direction the camera looks along and the resulting image axes (u right, v up):
/// ±Y: u = x, v = z;  ±X: u = y, v = z;  ±Z: u = x, v = y. The depth grows along the look
/// direction, so looking along +Y the sphere with the smallest y is in front.
enum class ViewAxis { PlusX, MinusX, PlusY, MinusY, PlusZ, MinusZ };

struct SphereSet {
    std::vector<std::array<double, 3>> centres;  ///< world (x, y, z)
    std::vector<double> radii;                   ///< one per centre
    std::vector<double> values;                  ///< one per centre (colour), or empty
};

/// A polyline or polygon over the view in world (u, v): a shoe, a die opening, the table.
struct ViewOutline {
    std::vector<std::array<double, 2>> points;
    bool closed = false;
    Rgb colour = kBlack;
    double width = 2.0;  ///< pixels
};

/// The closed outline of the rectangle [u0, u1] × [v0, v1].
ViewOutline rectangleOutline(double u0, double v0, double u1, double v1, Rgb colour = kBlack,
                             double width = 2.0);

struct SphereViewSpec {
    ViewAxis look = ViewAxis::PlusY;
    /// The window in world (u, v). The picture starts at (u0, v1), its top-left corner, and
    /// has ⌈(u1 − u0) / pixel⌉ × ⌈(v1 − v0) / pixel⌉ pixels.
    double u0 = 0, u1 = 1, v0 = 0, v1 = 1;
    double pixel = 0.01;  ///< world length of one pixel's side
    /// Only spheres whose centre depth lies in this range are drawn (and counted).
    std::optional<double> depthMin, depthMax;

    ColourMap map = ColourMap::viridis();
    double valueMin = 0, valueMax = 1;  ///< the colour range of SphereSet::values
    Rgb sphereColour{150, 150, 150};    ///< when SphereSet::values is empty
    Rgb background = kWhite;
    /// How much darker the farthest drawn sphere is than the nearest (0: no depth cue).
    double depthCue = 0.3;

    // Figure only (writeSphereViewPng, sphereViewFigure):
    std::string title;
    std::string uLabel, vLabel;  ///< with units, e.g. "x (mm)"
    double labelScale = 1.0;     ///< tick labels show world × labelScale
    std::string valueLabel;      ///< colour bar label with unit; empty and no values: no bar
    std::vector<ViewOutline> outlines;
    std::vector<std::string> notes;
};

/// Which parts of each pixel some sphere covers, on kSub × kSub sub-samples.
struct SilhouetteMask {
    static constexpr int kSub = 4;
    int width = 0, height = 0;  ///< pixels
    double u0 = 0, v1 = 0;      ///< world (u, v) of the top-left corner of pixel (0, 0)
    double pixel = 1;           ///< world length of a pixel's side
    /// One bit per sub-sample, bit (sy · kSub + sx), sy = 0 the top row of the pixel;
    /// row-major, top row of pixels first.
    std::vector<std::uint16_t> bits;

    /// Covered fraction of pixel (i, j) (column i, row j from the top).
    double coverage(int i, int j) const;
    /// World u of pixel column i's centre, world v of pixel row j's centre.
    double uCentre(int i) const { return u0 + (i + 0.5) * pixel; }
    double vCentre(int j) const { return v1 - (j + 0.5) * pixel; }
};

struct SphereView {
    Canvas picture;  ///< the window alone, one pixel per `pixel`, no axes
    SilhouetteMask mask;
    std::size_t drawn = 0;  ///< spheres that touched the window
};

/// Renders the window: shaded discs, nearest in front, anti-aliased edges, and the mask.
SphereView renderSphereView(const SphereViewSpec& spec, const SphereSet& spheres);

/// The mask alone (no shading): what a measurement every output interval needs.
SilhouetteMask renderSilhouette(const SphereViewSpec& spec, const SphereSet& spheres);

/// The picture framed: title, axes, outlines, colour bar, notes.
Canvas sphereViewFigure(const SphereViewSpec& spec, const SphereView& view);

/// Renders, frames and writes the PNG atomically; returns the mask for measurements.
SilhouetteMask writeSphereViewPng(const SphereViewSpec& spec, const SphereSet& spheres,
                                  const std::filesystem::path& path);

/// Covered area in world units²: covered sub-samples × (pixel / kSub)².
double projectedArea(const SilhouetteMask& mask);

/// Covered area inside the world rectangle [u0, u1] × [v0, v1] (sub-samples whose centres lie
/// in it): the powder inside the shoe, not what spilled beside it.
double projectedArea(const SilhouetteMask& mask, double u0, double u1, double v0, double v1);

/// The top of the silhouette per pixel column: h[i] = the highest covered v in column i at
/// u[i] (the top edge of the highest covered sub-sample row, which is unbiased for a
/// surface crossing a pixel at a random height), NaN where the column is empty.
struct SurfaceProfile {
    std::vector<double> u;
    std::vector<double> h;
};
SurfaceProfile surfaceProfile(const SilhouetteMask& mask);

}  // namespace sdfdem
