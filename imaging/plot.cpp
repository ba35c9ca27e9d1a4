#include "imaging/plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>

#include "core/error.h"
#include "imaging/axes.h"
#include "imaging/colormap.h"
#include "imaging/figure.h"
#include "imaging/png_file.h"
#include "imaging/text.h"
#include "imaging/ticks.h"

namespace sdfdem {

namespace {

constexpr int kPad = 10;
constexpr double kTitleSize = 18;
constexpr double kLegendFontSize = 14;
constexpr int kLegendSample = 32;  // pixels of line shown per legend entry

bool usable(double v, bool logAxis) {
    return std::isfinite(v) && (!logAxis || v > 0);
}

// The data range of one axis over the points that are drawn, error bars included.
std::pair<double, double> dataRange(const std::vector<PlotSeries>& series, bool isX, bool logAxis,
                                    bool otherLog) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    auto include = [&](double v) {
        if (usable(v, logAxis)) lo = std::min(lo, v), hi = std::max(hi, v);
    };
    for (const PlotSeries& s : series)
        for (std::size_t i = 0; i < s.x.size(); ++i) {
            const double v = isX ? s.x[i] : s.y[i];
            const double other = isX ? s.y[i] : s.x[i];
            if (!usable(v, logAxis) || !usable(other, otherLog)) continue;
            include(v);
            if (!isX && i < s.yError.size() && std::isfinite(s.yError[i])) {
                include(v - std::abs(s.yError[i]));
                include(v + std::abs(s.yError[i]));
            }
        }
    return {lo, hi};
}

AxisSpec axisFor(const std::vector<PlotSeries>& series, bool isX, bool logAxis, bool otherLog,
                 const std::string& label, std::optional<double> min, std::optional<double> max) {
    auto [lo, hi] = dataRange(series, isX, logAxis, otherLog);
    if (!(lo <= hi)) lo = hi = logAxis ? 1.0 : 0.0;
    auto [plo, phi] = paddedRange(lo, hi, logAxis);
    AxisSpec a;
    a.label = label;
    a.log = logAxis;
    a.min = min.value_or(plo);
    a.max = max.value_or(phi);
    if (logAxis && !(a.min > 0)) a.min = plo;  // a limit of 0 on a log axis means "from the data"
    if (!(a.max > a.min)) std::tie(a.min, a.max) = paddedRange(a.min, a.min, logAxis);
    return a;
}

struct LegendBox {
    int x0, y0, x1, y1;
};

void drawLegendSample(Canvas& c, const PlotSeries& s, const Rgb& colour, double x, double y) {
    if (s.line) {
        c.polyline({{x, y}, {x + kLegendSample, y}}, s.lineWidth, colour, s.dashed ? 6.0 : 0.0);
    }
    if (s.markers) c.disc(x + 0.5 * kLegendSample, y, s.markerRadius, colour);
}

void checkSeries(const std::vector<PlotSeries>& series) {
    for (const PlotSeries& s : series) {
        SDFDEM_ASSERT(s.x.size() == s.y.size(), "a plot series needs as many x as y values");
        SDFDEM_ASSERT(s.yError.empty() || s.yError.size() == s.y.size(),
                      "a plot series needs one error per point or none");
    }
}

// Layout: the bottom margin is fixed by the fonts; the left one depends on the y labels and so
// on the frame height; the right one on the last x label.
AxesFrame plotFrame(const PlotSpec& spec, const AxisSpec& x, const AxisSpec& y,
                    const AxesStyle& style) {
    // Without a title the top y tick label, centred on the frame's edge, still needs room.
    const int top = spec.title.empty() ? 2 * kPad : kPad + static_cast<int>(kTitleSize) + 14;
    const AxesMargins probe = axesMargins(x, y, std::max(1, spec.height - top), style);
    const int frameHeight = std::max(20, spec.height - top - probe.bottom - kPad / 2);
    const AxesMargins m = axesMargins(x, y, frameHeight, style);
    const int left = m.left + kPad / 2;
    int right = 2 * kPad;
    {
        const AxisTicks t = axisTicks(x, std::max(20, spec.width - left - right), true, style);
        if (!t.labels.empty())
            right = std::max(
                right, static_cast<int>(std::ceil(
                           0.5 * Font::regular().width(t.labels.back(), style.tickFontSize))) +
                           kPad);
    }
    return AxesFrame{left, top, std::max(20, spec.width - left - right), frameHeight, x, y};
}

// The series' points in pixels, a new run wherever a point cannot be drawn (not finite, or
// ≤ 0 on a log axis), so that lines break there.
std::vector<std::vector<PixelPoint>> pixelRuns(const PlotSeries& s, const PlotSpec& spec,
                                               const AxesFrame& frame) {
    std::vector<std::vector<PixelPoint>> runs(1);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        if (!usable(s.x[i], spec.logX) || !usable(s.y[i], spec.logY)) {
            if (!runs.back().empty()) runs.emplace_back();
            continue;
        }
        runs.back().push_back({frame.toPixelX(s.x[i]), frame.toPixelY(s.y[i])});
    }
    return runs;
}

// The runs' lines; the pixels they cover are added to `occupied`, lines between the points too.
void drawRuns(Canvas& canvas, const PlotSeries& s, const Rgb& colour,
              const std::vector<std::vector<PixelPoint>>& runs, std::vector<PixelPoint>& occupied) {
    for (const auto& run : runs) {
        if (s.line) canvas.polyline(run, s.lineWidth, colour, s.dashed ? 8.0 : 0.0);
        for (std::size_t i = 0; i < run.size(); ++i) {
            occupied.push_back(run[i]);
            // Lines occupy the space between points too.
            if (s.line && i > 0)
                for (int q = 1; q < 8; ++q)
                    occupied.push_back({run[i - 1].x + q / 8.0 * (run[i].x - run[i - 1].x),
                                        run[i - 1].y + q / 8.0 * (run[i].y - run[i - 1].y)});
        }
    }
}

// y ± error as a vertical bar with caps; a lower end ≤ 0 on a log axis runs to the frame's
// bottom, without a cap.
void drawErrorBars(Canvas& canvas, const PlotSeries& s, const Rgb& colour, const PlotSpec& spec,
                   const AxesFrame& frame) {
    for (std::size_t i = 0; i < s.x.size() && !s.yError.empty(); ++i) {
        if (!usable(s.x[i], spec.logX) || !std::isfinite(s.y[i]) || !std::isfinite(s.yError[i]))
            continue;
        const double px = frame.toPixelX(s.x[i]);
        const double lo = s.y[i] - std::abs(s.yError[i]), hi = s.y[i] + std::abs(s.yError[i]);
        const double pyHi = frame.toPixelY(hi);
        double pyLo = usable(lo, spec.logY) ? frame.toPixelY(lo) : frame.top + frame.height;
        canvas.line(px, pyLo, px, pyHi, 1.5, colour);
        canvas.line(px - 4, pyHi, px + 4, pyHi, 1.5, colour);
        if (usable(lo, spec.logY)) canvas.line(px - 4, pyLo, px + 4, pyLo, 1.5, colour);
    }
}

void drawMarkers(Canvas& canvas, const PlotSeries& s, const Rgb& colour, const PlotSpec& spec,
                 const AxesFrame& frame) {
    for (std::size_t i = 0; i < s.x.size(); ++i)
        if (usable(s.x[i], spec.logX) && usable(s.y[i], spec.logY)) {
            const double px = frame.toPixelX(s.x[i]), py = frame.toPixelY(s.y[i]);
            // A thin white ring keeps overlapping points apart.
            canvas.disc(px, py, s.markerRadius + 1.0, kWhite);
            canvas.disc(px, py, s.markerRadius, colour);
        }
}

// Every series, clipped to the frame; returns the pixels the data cover, for the legend.
std::vector<PixelPoint> drawSeries(Canvas& canvas, const PlotSpec& spec,
                                   const std::vector<PlotSeries>& series, const AxesFrame& frame) {
    canvas.setClip(frame.left, frame.top, frame.left + frame.width, frame.top + frame.height);
    std::vector<PixelPoint> occupied;
    for (std::size_t k = 0; k < series.size(); ++k) {
        const PlotSeries& s = series[k];
        const Rgb colour = s.colour.value_or(seriesColour(k));
        drawRuns(canvas, s, colour, pixelRuns(s, spec, frame), occupied);
        drawErrorBars(canvas, s, colour, spec, frame);
        if (s.markers) drawMarkers(canvas, s, colour, spec, frame);
    }
    canvas.resetClip();
    return occupied;
}

// The corner the legend goes to: the one asked for, or (Auto) the one hiding the fewest
// occupied pixels, upper right first.
LegendBox placeLegend(LegendPosition position, const AxesFrame& frame, int boxW, int boxH,
                      const std::vector<PixelPoint>& occupied) {
    const int inset = 10;
    const int fl = frame.left + inset, fr = frame.left + frame.width - inset - boxW;
    const int ft = frame.top + inset, fb = frame.top + frame.height - inset - boxH;
    const std::array<std::pair<LegendPosition, LegendBox>, 4> corners{{
        {LegendPosition::UpperRight, {fr, ft, fr + boxW, ft + boxH}},
        {LegendPosition::UpperLeft, {fl, ft, fl + boxW, ft + boxH}},
        {LegendPosition::LowerRight, {fr, fb, fr + boxW, fb + boxH}},
        {LegendPosition::LowerLeft, {fl, fb, fl + boxW, fb + boxH}},
    }};
    LegendBox box = corners[0].second;
    if (position == LegendPosition::Auto) {
        std::size_t fewest = std::numeric_limits<std::size_t>::max();
        for (const auto& [corner, candidate] : corners) {
            std::size_t hidden = 0;
            for (const PixelPoint& p : occupied)
                hidden += p.x >= candidate.x0 - 4 && p.x <= candidate.x1 + 4 &&
                          p.y >= candidate.y0 - 4 && p.y <= candidate.y1 + 4;
            if (hidden < fewest) fewest = hidden, box = candidate;
        }
    } else {
        for (const auto& [corner, candidate] : corners)
            if (corner == position) box = candidate;
    }
    return box;
}

// The labelled series listed in a box inside the frame. One series needs no legend unless
// asked for: the axis label already names it.
void drawLegend(Canvas& canvas, const PlotSpec& spec, const std::vector<PlotSeries>& series,
                const AxesFrame& frame, const std::vector<PixelPoint>& occupied) {
    std::vector<std::size_t> listed;
    for (std::size_t k = 0; k < series.size(); ++k)
        if (!series[k].label.empty()) listed.push_back(k);
    if (listed.empty() || spec.legend == LegendPosition::None ||
        (listed.size() == 1 && spec.legend == LegendPosition::Auto))
        return;
    const Font& font = Font::regular();
    double textWidth = 0;
    for (std::size_t k : listed)
        textWidth = std::max(textWidth, font.width(series[k].label, kLegendFontSize));
    const int rowHeight = static_cast<int>(std::ceil(1.6 * kLegendFontSize));
    const int boxW = std::min(frame.width - 8,
                              8 + kLegendSample + 8 + static_cast<int>(std::ceil(textWidth)) + 10);
    const int boxH = 6 + rowHeight * static_cast<int>(listed.size()) + 4;
    const LegendBox box = placeLegend(spec.legend, frame, boxW, boxH, occupied);
    canvas.fillRect(box.x0, box.y0, box.x1, box.y1, kWhite, 0.88);
    canvas.strokeRect(box.x0, box.y0, box.x1, box.y1, Rgb{160, 160, 160});
    TextStyle label;
    label.size = kLegendFontSize;
    label.v = VAlign::Middle;
    for (std::size_t r = 0; r < listed.size(); ++r) {
        const PlotSeries& s = series[listed[r]];
        const double cy = box.y0 + 6 + rowHeight * (r + 0.5);
        drawLegendSample(canvas, s, s.colour.value_or(seriesColour(listed[r])), box.x0 + 8, cy);
        canvas.setClip(box.x0, box.y0, box.x1 - 4, box.y1);  // a too-long label is cut, not spilled
        font.draw(canvas, box.x0 + 8 + kLegendSample + 8, cy, s.label, label);
        canvas.resetClip();
    }
}

}  // namespace

Canvas renderPlot(const PlotSpec& spec, const std::vector<PlotSeries>& series) {
    checkSeries(series);
    Canvas canvas(spec.width, spec.height);
    const AxisSpec x =
        axisFor(series, true, spec.logX, spec.logY, spec.xLabel, spec.xMin, spec.xMax);
    const AxisSpec y =
        axisFor(series, false, spec.logY, spec.logX, spec.yLabel, spec.yMin, spec.yMax);
    AxesStyle style;
    style.grid = spec.grid;
    const AxesFrame frame = plotFrame(spec, x, y, style);

    if (spec.grid) drawGrid(canvas, frame, style);
    const std::vector<PixelPoint> occupied = drawSeries(canvas, spec, series, frame);
    drawAxes(canvas, frame, style);
    drawTitle(canvas, frame, spec.title, kTitleSize, kPad + Font::bold().ascent(kTitleSize));
    drawLegend(canvas, spec, series, frame, occupied);
    return canvas;
}

void writePlotPng(const PlotSpec& spec, const std::vector<PlotSeries>& series,
                  const std::filesystem::path& path) {
    writePng(renderPlot(spec, series), path);
}

}  // namespace sdfdem
