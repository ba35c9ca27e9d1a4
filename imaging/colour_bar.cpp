#include "imaging/colour_bar.h"

#include <algorithm>
#include <cmath>

#include "imaging/axes.h"
#include "imaging/text.h"

namespace sdfdem {

namespace {

AxisSpec barAxis(const ColourBarSpec& bar) {
    AxisSpec a;
    a.min = bar.min;
    a.max = bar.max > bar.min ? bar.max : bar.min + 1;
    return a;
}

AxesStyle barStyle(const ColourBarSpec& bar) {
    AxesStyle s;
    s.tickFontSize = bar.tickFontSize;
    return s;
}

}  // namespace

int colourBarWidth(const ColourBarSpec& bar, int height) {
    const AxisTicks ticks = axisTicks(barAxis(bar), height, false, barStyle(bar));
    double widest = 0;
    for (const std::string& s : ticks.labels)
        widest = std::max(widest, Font::regular().width(s, bar.tickFontSize));
    return bar.barWidth + 1 + 5 + 4 + static_cast<int>(std::ceil(widest)) +
           (bar.label.empty() ? 0 : 8 + static_cast<int>(std::ceil(bar.labelFontSize))) + 4;
}

void drawColourBar(Canvas& canvas, int x, int top, int height, const ColourBarSpec& bar) {
    height = std::max(height, 2);
    for (int j = 0; j < height; ++j) {
        // Row j shows the value at its centre, so the extremes are the colours of min and max.
        const double t = 1.0 - (j + 0.5) / height;
        canvas.fillRect(x, top + j, x + bar.barWidth, top + j + 1, bar.map.at(t));
    }
    canvas.strokeRect(x - 1, top - 1, x + bar.barWidth + 1, top + height + 1, kBlack);

    const AxisSpec axis = barAxis(bar);
    const AxisTicks ticks = axisTicks(axis, height, false, barStyle(bar));
    const Font& font = Font::regular();
    TextStyle tick;
    tick.size = bar.tickFontSize;
    tick.v = VAlign::Middle;
    double widest = 0;
    const int right = x + bar.barWidth + 1;
    for (std::size_t i = 0; i < ticks.major.size(); ++i) {
        const double f = (ticks.major[i] - axis.min) / (axis.max - axis.min);
        const int py =
            std::clamp(static_cast<int>(std::floor(top + (1 - f) * height)), top - 1, top + height);
        canvas.fillRect(right, py, right + 5, py + 1, kBlack);
        font.draw(canvas, right + 5 + 4, py + 0.5, ticks.labels[i], tick);
        widest = std::max(widest, font.width(ticks.labels[i], bar.tickFontSize));
    }
    if (!bar.label.empty()) {
        TextStyle label;
        label.size = bar.labelFontSize;
        label.vertical = true;
        label.h = HAlign::Centre;
        label.v = VAlign::Top;  // the glyphs' tops face the tick labels
        font.draw(canvas, right + 5 + 4 + std::ceil(widest) + 8, top + 0.5 * height, bar.label,
                  label);
    }
}

}  // namespace sdfdem
