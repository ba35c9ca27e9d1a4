// Axes around a rectangle of a Canvas: the frame, outward ticks at nice values (linear or
// logarithmic), tick labels that never overlap (fewer ticks are chosen until they fit), axis
// labels (the y label reads upwards), optional grid lines. Plots, field maps and sphere views
// all draw their axes here, so every picture of the project reads the same way.
//
// Example:
//   AxisSpec x{"time t (s)", 0.0, 0.43};
//   AxisSpec y{"fill ratio δ", 0.0, 1.0};
//   AxesStyle style;
//   AxesMargins m = axesMargins(x, y, 400, style);          // room for labels, in pixels
//   AxesFrame frame{m.left, 40, 600, 400, x, y};
//   drawGrid(canvas, frame, style);                         // under the data
//   canvas.line(frame.toPixelX(0.1), frame.toPixelY(0.5), ...);
//   drawAxes(canvas, frame, style);                         // over the data
#pragma once

#include <string>
#include <vector>

#include "imaging/canvas.h"

namespace sdfdem {

struct AxisSpec {
    std::string label;  ///< with its unit, e.g. "shoe speed v (m/s)"; empty: no label
    double min = 0;     ///< world value at the left (x) or bottom (y) edge
    double max = 1;     ///< world value at the right or top edge
    bool log = false;   ///< logarithmic (min > 0)
    /// Tick labels show world value × labelScale, and ticks fall on round numbers of the
    /// scaled value: 1e3 labels a metre axis in millimetres.
    double labelScale = 1.0;
};

struct AxesStyle {
    double tickFontSize = 14;
    double labelFontSize = 16;
    int tickLength = 5;
    int minorTickLength = 3;
    bool grid = false;
    Rgb gridColour{226, 226, 226};
    Rgb frameColour = kBlack;
};

/// A rectangle of canvas pixels [left, left + width) × [top, top + height) and the world
/// ranges at its edges.
struct AxesFrame {
    int left = 0, top = 0, width = 1, height = 1;
    AxisSpec x, y;

    /// Canvas x of a world x (continuous; NaN for x ≤ 0 on a log axis).
    double toPixelX(double x) const;
    /// Canvas y of a world y (y up, canvas rows down).
    double toPixelY(double y) const;
};

/// Ticks of one axis as drawn: world positions and their labels.
struct AxisTicks {
    std::vector<double> major;
    std::vector<std::string> labels;
    std::vector<double> minor;
};

/// The ticks drawn along an axis of `lengthPx` pixels, as many as fit without the labels
/// touching (horizontal: by their widths; vertical: by the font height).
AxisTicks axisTicks(const AxisSpec& axis, int lengthPx, bool horizontal, const AxesStyle& style);

/// Room needed around a frame for the ticks and labels of drawAxes.
struct AxesMargins {
    int left = 0;    ///< tick marks, tick labels and the y label
    int bottom = 0;  ///< tick marks, tick labels and the x label
};

/// @param frameHeight  the height of the frame; the y ticks and so their widths depend on it
AxesMargins axesMargins(const AxisSpec& x, const AxisSpec& y, int frameHeight,
                        const AxesStyle& style);

/// Light lines at the major ticks inside the frame.
void drawGrid(Canvas& canvas, const AxesFrame& frame, const AxesStyle& style);

/// The frame (one pixel outside the rectangle, so it never hides data), ticks, tick labels
/// and axis labels, laid out as axesMargins() reserved.
void drawAxes(Canvas& canvas, const AxesFrame& frame, const AxesStyle& style);

}  // namespace sdfdem
