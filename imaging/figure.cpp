#include "imaging/figure.h"

#include <algorithm>
#include <cmath>

#include "imaging/text.h"

namespace sdfdem {

namespace {
constexpr int kPad = 10;     // outer margin of every figure
constexpr int kBarGap = 22;  // between the frame and the colour bar
constexpr int kMinBarHeight = 150;
}  // namespace

void drawTitle(Canvas& canvas, const AxesFrame& frame, const std::string& title, double size,
               double baseline) {
    if (title.empty()) return;
    const Font& font = Font::bold();
    // A title wider than the canvas is set smaller rather than cut off.
    const double room = canvas.width() - 2.0 * kPad;
    double w = font.width(title, size);
    if (w > room && w > 0) {
        size *= std::max(0.6, room / w);
        w = font.width(title, size);
    }
    double x = frame.left + 0.5 * frame.width - 0.5 * w;
    x = std::clamp(x, static_cast<double>(kPad), std::max<double>(kPad, canvas.width() - kPad - w));
    TextStyle s;
    s.size = size;
    font.draw(canvas, x, baseline, title, s);
}

ImageFigure composeImageFigure(const Canvas& picture, const ImageFigureSpec& spec) {
    const Font& font = Font::regular();
    const int pw = picture.width(), ph = picture.height();
    const AxesMargins m = axesMargins(spec.u, spec.v, ph, spec.axes);

    const int titleHeight =
        spec.title.empty() ? 0 : static_cast<int>(std::ceil(spec.titleFontSize)) + 12;
    const int top = kPad + titleHeight + 6;
    const int left = std::max(m.left + kPad / 2, kPad);
    const int barHeight = std::max(ph, kMinBarHeight);
    int right = kPad;
    if (spec.colourBar) {
        right = kBarGap + colourBarWidth(*spec.colourBar, barHeight) + kPad;
    } else {
        // Room for half of the last u tick label, which is centred on the right edge.
        const AxisTicks t = axisTicks(spec.u, pw, true, spec.axes);
        if (!t.labels.empty())
            right = std::max(
                right, static_cast<int>(
                           std::ceil(0.5 * font.width(t.labels.back(), spec.axes.tickFontSize))) +
                           kPad);
    }
    const double noteStep = std::ceil(1.5 * spec.noteFontSize);
    const int bodyHeight = spec.colourBar ? std::max(ph + m.bottom, barHeight + 8) : ph + m.bottom;
    const int height = top + bodyHeight +
                       static_cast<int>(noteStep * static_cast<double>(spec.notes.size())) + kPad;

    int width = left + pw + right;
    if (!spec.title.empty())
        width = std::max(
            width, static_cast<int>(std::ceil(Font::bold().width(spec.title, spec.titleFontSize))) +
                       2 * kPad);
    for (std::size_t i = 0; i < spec.notes.size(); ++i) {
        const int extra = i + 1 == spec.notes.size() ? spec.noteExtraWidth : 0;
        width = std::max(
            width, left +
                       static_cast<int>(std::ceil(font.width(spec.notes[i], spec.noteFontSize))) +
                       extra + kPad);
    }

    ImageFigure fig{Canvas(width, height), AxesFrame{left, top, pw, ph, spec.u, spec.v}, {}, 0, {}};
    fig.canvas.blit(picture, left, top);
    drawAxes(fig.canvas, fig.frame, spec.axes);
    if (spec.colourBar)
        drawColourBar(fig.canvas, left + pw + kBarGap, top, barHeight, *spec.colourBar);
    drawTitle(fig.canvas, fig.frame, spec.title, spec.titleFontSize,
              kPad + Font::bold().ascent(spec.titleFontSize));

    TextStyle note;
    note.size = spec.noteFontSize;
    fig.noteLeft = left;
    double baseline = top + bodyHeight + font.ascent(spec.noteFontSize);
    for (const std::string& line : spec.notes) {
        font.draw(fig.canvas, fig.noteLeft, baseline, line, note);
        fig.noteBaselines.push_back(baseline);
        fig.noteEnds.push_back(fig.noteLeft + font.width(line, spec.noteFontSize));
        baseline += noteStep;
    }
    return fig;
}

}  // namespace sdfdem
