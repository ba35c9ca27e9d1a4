// A vertical colour bar: the map from min (bottom) to max (top), nice ticks with labels on its
// right and the quantity's label with its unit reading upwards beside them.
//
// Example:
//   ColourBarSpec bar;
//   bar.max = 0.5;
//   bar.label = "speed (m/s)";                  // viridis from 0 to 0.5
//   int room = colourBarWidth(bar, 400);          // pixels from the bar's left edge
//   drawColourBar(canvas, x, top, 400, bar);
#pragma once

#include <string>

#include "imaging/canvas.h"
#include "imaging/colormap.h"

namespace sdfdem {

struct ColourBarSpec {
    ColourMap map = ColourMap::viridis();
    double min = 0;     ///< value at the bottom, in the units of the label
    double max = 1;     ///< value at the top
    std::string label;  ///< e.g. "packing fraction" or "φ (mm)"
    int barWidth = 18;  ///< pixels
    double tickFontSize = 14;
    double labelFontSize = 16;
};

/// Width (pixels) the bar, its tick labels and its label take, from the bar's left edge.
int colourBarWidth(const ColourBarSpec& bar, int height);

/// Draws the bar with its left edge at x and its top at `top`, `height` pixels tall.
void drawColourBar(Canvas& canvas, int x, int top, int height, const ColourBarSpec& bar);

}  // namespace sdfdem
