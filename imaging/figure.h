// A picture with physical axes: a raster already drawn at its final pixel size (a slice, a
// field map, a sphere view) framed with a title, u and v axes in world units, an optional
// colour bar on the right and lines of notes underneath. The picture keeps its pixels one to
// one, so the figure is as sharp as the data; the canvas grows to fit the text around it.
//
// Example:
//   Canvas picture(600, 200);                       // one pixel = 0.1 mm
//   ... draw the data ...
//   ImageFigureSpec spec;
//   spec.title = "die fill, top view";
//   spec.u = {"x (mm)", -30e-3, 30e-3, false, 1e3};  // world metres, labelled in mm
//   spec.v = {"y (mm)", -10e-3, 10e-3, false, 1e3};
//   ColourBarSpec bar;
//   bar.max = 0.7;
//   bar.label = "packing fraction";
//   spec.colourBar = bar;
//   ImageFigure fig = composeImageFigure(picture, spec);
//   fig.canvas.line(fig.frame.toPixelX(0.0), ...);   // overlays in world coordinates
//   writePng(fig.canvas, "fill_top.png");
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "imaging/axes.h"
#include "imaging/canvas.h"
#include "imaging/colour_bar.h"

namespace sdfdem {

struct ImageFigureSpec {
    std::string title;
    AxisSpec u;  ///< horizontal: world values at the picture's left and right edges
    AxisSpec v;  ///< vertical: world values at the picture's bottom and top edges
    std::optional<ColourBarSpec> colourBar;
    std::vector<std::string> notes;  ///< lines of text under the figure (legends of overlays)
    /// Pixels the caller will draw right of the last note line (e.g. an arrow key).
    int noteExtraWidth = 0;
    double titleFontSize = 18;
    double noteFontSize = 13;
    AxesStyle axes;
};

struct ImageFigure {
    Canvas canvas;
    AxesFrame frame;                    ///< where the picture is, with its world ranges
    std::vector<double> noteBaselines;  ///< canvas y of each note line's baseline
    double noteLeft = 0;                ///< canvas x where the note lines start
    std::vector<double> noteEnds;       ///< canvas x where each note line ends
};

/// Frames `picture` as described; the picture's pixels land unchanged inside `frame`.
ImageFigure composeImageFigure(const Canvas& picture, const ImageFigureSpec& spec);

/// The title, bold and centred over the frame but kept inside the canvas.
void drawTitle(Canvas& canvas, const AxesFrame& frame, const std::string& title, double size,
               double baseline);

}  // namespace sdfdem
