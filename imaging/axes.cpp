#include "imaging/axes.h"

#include <algorithm>
#include <cmath>

#include "imaging/text.h"
#include "imaging/ticks.h"

namespace sdfdem {

namespace {

// Position of a world value along an axis as a fraction of its length (0 at min).
double axisFraction(const AxisSpec& a, double v) {
    if (a.log) {
        if (!(v > 0) || !(a.min > 0)) return std::nan("");
        return std::log(v / a.min) / std::log(a.max / a.min);
    }
    return (v - a.min) / (a.max - a.min);
}

double widestLabel(const std::vector<std::string>& labels, double size) {
    double w = 0;
    for (const std::string& s : labels) w = std::max(w, Font::regular().width(s, size));
    return w;
}

int ceilInt(double v) {
    return static_cast<int>(std::ceil(v));
}

}  // namespace

double AxesFrame::toPixelX(double v) const {
    return left + axisFraction(x, v) * width;
}

double AxesFrame::toPixelY(double v) const {
    return top + (1.0 - axisFraction(y, v)) * height;
}

AxisTicks axisTicks(const AxisSpec& axis, int lengthPx, bool horizontal, const AxesStyle& style) {
    const double s = axis.labelScale > 0 ? axis.labelScale : 1.0;
    const double lo = std::min(axis.min, axis.max) * s, hi = std::max(axis.min, axis.max) * s;
    const Font& font = Font::regular();
    const int start = std::clamp(lengthPx / (horizontal ? 70 : 30), 2, 11);
    AxisTicks best;
    for (int maxTicks = start; maxTicks >= 2; --maxTicks) {
        AxisTicks t;
        std::vector<double> shown;
        if (axis.log) {
            const LogTicks lt = logTicks(lo, hi, maxTicks);
            shown = lt.major;
            t.labels = logTickLabels(shown);
            for (double v : lt.minor) t.minor.push_back(v / s);
        } else {
            shown = niceTicks(lo, hi, maxTicks);
            t.labels = tickLabels(shown);
        }
        for (double v : shown) t.major.push_back(v / s);
        // Labels fit when neighbours keep a gap: widths across a horizontal axis, the line
        // height along a vertical one.
        bool fits = true;
        const double length = std::max(1, lengthPx);
        for (std::size_t i = 1; i < t.major.size(); ++i) {
            const double gap = length * std::abs(axisFraction(axis, t.major[i]) -
                                                 axisFraction(axis, t.major[i - 1]));
            const double need = horizontal
                                    ? 0.5 * (font.width(t.labels[i], style.tickFontSize) +
                                             font.width(t.labels[i - 1], style.tickFontSize)) +
                                          12
                                    : 1.6 * style.tickFontSize;
            if (gap < need) fits = false;
        }
        best = t;
        if (fits) break;
    }
    return best;
}

AxesMargins axesMargins(const AxisSpec& x, const AxisSpec& y, int frameHeight,
                        const AxesStyle& style) {
    AxesMargins m;
    const AxisTicks yTicks = axisTicks(y, frameHeight, false, style);
    m.left = 1 + style.tickLength + 5 + ceilInt(widestLabel(yTicks.labels, style.tickFontSize)) +
             (y.label.empty() ? 0 : 8 + ceilInt(style.labelFontSize)) + 6;
    m.bottom = 1 + style.tickLength + 4 + ceilInt(style.tickFontSize) +
               (x.label.empty() ? 0 : 6 + ceilInt(style.labelFontSize)) + 4;
    return m;
}

void drawGrid(Canvas& canvas, const AxesFrame& f, const AxesStyle& style) {
    const AxisTicks xt = axisTicks(f.x, f.width, true, style);
    const AxisTicks yt = axisTicks(f.y, f.height, false, style);
    for (double v : xt.major) {
        const int px = static_cast<int>(std::floor(f.toPixelX(v)));
        if (px > f.left && px < f.left + f.width - 1)
            canvas.fillRect(px, f.top, px + 1, f.top + f.height, style.gridColour);
    }
    for (double v : yt.major) {
        const int py = static_cast<int>(std::floor(f.toPixelY(v)));
        if (py > f.top && py < f.top + f.height - 1)
            canvas.fillRect(f.left, py, f.left + f.width, py + 1, style.gridColour);
    }
}

void drawAxes(Canvas& canvas, const AxesFrame& f, const AxesStyle& style) {
    const Font& font = Font::regular();
    const Rgb ink = style.frameColour;
    const int right = f.left + f.width, bottom = f.top + f.height;
    canvas.strokeRect(f.left - 1, f.top - 1, right + 1, bottom + 1, ink);

    const AxisTicks xt = axisTicks(f.x, f.width, true, style);
    const AxisTicks yt = axisTicks(f.y, f.height, false, style);
    TextStyle tick;
    tick.size = style.tickFontSize;
    tick.colour = ink;

    // x: ticks below the frame, labels centred under them.
    tick.h = HAlign::Centre;
    tick.v = VAlign::Top;
    for (std::size_t i = 0; i < xt.major.size(); ++i) {
        const int px =
            std::clamp(static_cast<int>(std::floor(f.toPixelX(xt.major[i]))), f.left - 1, right);
        canvas.fillRect(px, bottom + 1, px + 1, bottom + 1 + style.tickLength, ink);
        font.draw(canvas, px + 0.5, bottom + 1 + style.tickLength + 4, xt.labels[i], tick);
    }
    for (double v : xt.minor) {
        const int px = static_cast<int>(std::floor(f.toPixelX(v)));
        if (px >= f.left - 1 && px <= right)
            canvas.fillRect(px, bottom + 1, px + 1, bottom + 1 + style.minorTickLength, ink);
    }

    // y: ticks left of the frame, labels right-aligned and centred on them.
    tick.h = HAlign::Right;
    tick.v = VAlign::Middle;
    for (std::size_t i = 0; i < yt.major.size(); ++i) {
        const int py =
            std::clamp(static_cast<int>(std::floor(f.toPixelY(yt.major[i]))), f.top - 1, bottom);
        canvas.fillRect(f.left - 1 - style.tickLength, py, f.left - 1, py + 1, ink);
        font.draw(canvas, f.left - 1 - style.tickLength - 5, py + 0.5, yt.labels[i], tick);
    }
    for (double v : yt.minor) {
        const int py = static_cast<int>(std::floor(f.toPixelY(v)));
        if (py >= f.top - 1 && py <= bottom)
            canvas.fillRect(f.left - 1 - style.minorTickLength, py, f.left - 1, py + 1, ink);
    }

    TextStyle label;
    label.size = style.labelFontSize;
    label.colour = ink;
    label.h = HAlign::Centre;
    if (!f.x.label.empty()) {
        label.v = VAlign::Top;
        font.draw(canvas, f.left + 0.5 * f.width,
                  bottom + 1 + style.tickLength + 4 + std::ceil(style.tickFontSize) + 6, f.x.label,
                  label);
    }
    if (!f.y.label.empty()) {
        const double widest = widestLabel(yt.labels, style.tickFontSize);
        label.vertical = true;
        label.v = VAlign::Bottom;  // the glyphs' bottoms face the tick labels
        font.draw(canvas, f.left - 1 - style.tickLength - 5 - std::ceil(widest) - 8,
                  f.top + 0.5 * f.height, f.y.label, label);
    }
}

}  // namespace sdfdem
