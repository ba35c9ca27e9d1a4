// x–y plots as PNG, drawn the way a scientist expects: a frame with nice ticks and labels
// (linear or logarithmic on either axis), axis labels with units, a title, light grid lines,
// several series — lines (a fitted law, a time series), markers (measured points), both, with
// optional error bars — and a legend placed where it hides the fewest points.
//
// Example (δ(v) of a sweep with the fitted critical-velocity law, on log–log axes):
//   PlotSeries data{"simulation", speeds, deltas};
//   data.line = false;
//   data.markers = true;
//   PlotSeries fit{"fit δ = (v_c/v)^n, v_c = 0.07 m/s, n = 1.3", vFit, deltaFit};
//   fit.dashed = true;
//   PlotSpec spec;
//   spec.title = "Fill ratio against shoe speed";
//   spec.xLabel = "shoe speed v (m/s)";
//   spec.yLabel = "fill ratio δ";
//   spec.logX = spec.logY = true;
//   writePlotPng(spec, {data, fit}, "out/sweep/sweep.png");
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "imaging/canvas.h"

namespace sdfdem {

struct PlotSeries {
    PlotSeries() = default;
    /// The common case in one line: a labelled line through (x, y).
    PlotSeries(std::string seriesLabel, std::vector<double> xs, std::vector<double> ys)
        : label(std::move(seriesLabel)), x(std::move(xs)), y(std::move(ys)) {}

    std::string label;           ///< shown in the legend; empty: not listed
    std::vector<double> x, y;    ///< same length; a non-finite value breaks the line there
    std::vector<double> yError;  ///< empty, or one symmetric error (± half-width) per point
    bool line = true;            ///< join the points
    bool markers = false;        ///< a filled circle at each point
    bool dashed = false;         ///< dashed line (a model or fit next to the data)
    std::optional<Rgb> colour;   ///< default: seriesColour(index of the series)
    double lineWidth = 2.0;      ///< pixels
    double markerRadius = 4.0;   ///< pixels
};

enum class LegendPosition { Auto, UpperRight, UpperLeft, LowerRight, LowerLeft, None };

struct PlotSpec {
    std::string title;
    std::string xLabel;  ///< with unit, e.g. "time t (s)"
    std::string yLabel;
    bool logX = false, logY = false;  ///< points ≤ 0 on a log axis are left out
    /// Axis limits; each one not given comes from the data, padded by 4% of the span.
    std::optional<double> xMin, xMax, yMin, yMax;
    int width = 900, height = 600;  ///< of the whole picture, pixels
    bool grid = true;
    LegendPosition legend = LegendPosition::Auto;
};

/// Draws the plot. Series whose x and y differ in length are a programming error (assert).
Canvas renderPlot(const PlotSpec& spec, const std::vector<PlotSeries>& series);

/// renderPlot, written atomically as a PNG (imaging/png_file.h).
void writePlotPng(const PlotSpec& spec, const std::vector<PlotSeries>& series,
                  const std::filesystem::path& path);

}  // namespace sdfdem
