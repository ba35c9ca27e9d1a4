#include "imaging/field_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include <fmt/format.h>

#include "core/error.h"
#include "imaging/figure.h"
#include "imaging/png_file.h"
#include "imaging/text.h"
#include "imaging/ticks.h"

namespace sdfdem {

namespace {

// The largest 1, 2 or 5 × 10^k not above v: a round length for the arrow key.
double roundDown125(double v) {
    const double p = std::pow(10.0, std::floor(std::log10(v)));
    for (double m : {5.0, 2.0, 1.0})
        if (m * p <= v * (1 + 1e-9)) return m * p;
    return p;
}

void drawOutlinedArrow(Canvas& c, double x0, double y0, double x1, double y1, const Rgb& colour) {
    const double len = std::hypot(x1 - x0, y1 - y0);
    if (len < 0.5) return;
    const double head = std::clamp(0.35 * len, 3.0, 9.0);
    // A dark edge one pixel wider than the arrow keeps a white arrow readable on yellow.
    if (colour != kBlack) c.arrow(x0, y0, x1, y1, 3.2, head + 1.5, Rgb{20, 20, 20});
    c.arrow(x0, y0, x1, y1, 1.4, head, colour);
}

// The colour range (the spec's limits, else the data's) and whether any cell has no data.
struct ColourRange {
    double min, max;
    bool missing;
};

ColourRange colourRange(const FieldMapSpec& spec, const ScalarField2D& f) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    bool missing = false;
    for (double v : f.values) {
        if (std::isfinite(v)) {
            lo = std::min(lo, v), hi = std::max(hi, v);
        } else {
            missing = true;
        }
    }
    if (!(lo <= hi)) lo = 0, hi = 1;
    double vmin = spec.valueMin.value_or(lo), vmax = spec.valueMax.value_or(hi);
    if (!(vmax > vmin)) std::tie(vmin, vmax) = paddedRange(vmin, vmin, false);
    return {vmin, vmax, missing};
}

// The cells as flat blocks, `scale` pixels per world unit on both axes (so shapes are true).
Canvas fieldPicture(const FieldMapSpec& spec, const ScalarField2D& f, const ColourRange& range,
                    double scale) {
    const int pw = std::max(1, static_cast<int>(std::lround(scale * (f.u1 - f.u0))));
    const int ph = std::max(1, static_cast<int>(std::lround(scale * (f.v1 - f.v0))));
    Canvas picture(pw, ph);
    for (int y = 0; y < ph; ++y) {
        const int j = std::clamp(static_cast<int>((1.0 - (y + 0.5) / ph) * f.nv), 0, f.nv - 1);
        for (int x = 0; x < pw; ++x) {
            const int i = std::clamp(static_cast<int>((x + 0.5) / pw * f.nu), 0, f.nu - 1);
            const double value = f.values[std::size_t(j) * f.nu + i];
            picture.set(x, y,
                        std::isfinite(value)
                            ? spec.map.at(ColourMap::normalise(value, range.min, range.max))
                            : kNoDataColour);
        }
    }
    return picture;
}

// How long the arrows are drawn, and the round value shown in the key under the map.
struct ArrowKey {
    double scale = 0;    // world length per unit of (du, dv)
    bool shown = false;  // there are arrows of some length, so a key
    double value = 0;    // the key's arrow, in arrow units
    double pixels = 0;   // its length on the canvas
    std::string text;
};

// Arrow lengths: given, or the longest spans 0.9 of the mean spacing of the arrows (one cell
// when there is an arrow per cell), so that neighbours do not run into each other.
ArrowKey arrowKey(const FieldMapSpec& spec, const ScalarField2D& f,
                  const std::vector<Arrow>& arrows, double mapScale) {
    double longest = 0;
    std::size_t shown = 0;
    for (const Arrow& a : arrows)
        if (std::isfinite(a.du) && std::isfinite(a.dv)) {
            longest = std::max(longest, std::hypot(a.du, a.dv));
            ++shown;
        }
    const double spacing =
        shown ? std::sqrt((f.u1 - f.u0) * (f.v1 - f.v0) / static_cast<double>(shown)) : 0.0;
    ArrowKey key;
    key.scale =
        spec.arrowScale > 0 ? spec.arrowScale : (longest > 0 ? 0.9 * spacing / longest : 0.0);
    if (longest > 0 && key.scale > 0) {
        key.shown = true;
        key.value = roundDown125(longest);
        key.pixels = key.value * key.scale * mapScale;
        key.text = withMinusSign(fmt::format("{:g} {}", key.value, spec.arrowUnit));
    }
    return key;
}

// The arrows over the map (clipped to it) and the key after the last note line.
void drawArrows(ImageFigure& fig, const ImageFigureSpec& fs, const std::vector<Arrow>& arrows,
                const ArrowKey& key, const Rgb& colour) {
    Canvas& c = fig.canvas;
    c.setClip(fig.frame.left, fig.frame.top, fig.frame.left + fig.frame.width,
              fig.frame.top + fig.frame.height);
    for (const Arrow& a : arrows) {
        if (!std::isfinite(a.du) || !std::isfinite(a.dv) || !std::isfinite(a.u) ||
            !std::isfinite(a.v))
            continue;
        const double hu = 0.5 * a.du * key.scale, hv = 0.5 * a.dv * key.scale;
        drawOutlinedArrow(c, fig.frame.toPixelX(a.u - hu), fig.frame.toPixelY(a.v - hv),
                          fig.frame.toPixelX(a.u + hu), fig.frame.toPixelY(a.v + hv), colour);
    }
    c.resetClip();
    const double y = fig.noteBaselines.back() - 0.5 * Font::regular().digitHeight(fs.noteFontSize);
    const double x = fig.noteEnds.back() + 12;
    drawOutlinedArrow(c, x, y, x + key.pixels, y, kBlack);
    TextStyle t;
    t.size = fs.noteFontSize;
    Font::regular().draw(c, x + key.pixels + 8, fig.noteBaselines.back(), key.text, t);
}

}  // namespace

Canvas renderFieldMap(const FieldMapSpec& spec, const ScalarField2D& f,
                      const std::vector<Arrow>& arrows) {
    SDFDEM_ASSERT(f.nu > 0 && f.nv > 0 && f.values.size() == std::size_t(f.nu) * f.nv,
                  "a field map needs nu × nv values");
    SDFDEM_ASSERT(f.u1 > f.u0 && f.v1 > f.v0, "a field map needs a positive extent");
    const ColourRange range = colourRange(spec, f);
    // Same scale on both axes, as large as the limits allow.
    const double scale = std::min(spec.maxWidth / (f.u1 - f.u0), spec.maxHeight / (f.v1 - f.v0));
    const Canvas picture = fieldPicture(spec, f, range, scale);

    ImageFigureSpec fs;
    fs.title = spec.title;
    fs.u = AxisSpec{spec.uLabel, f.u0, f.u1, false, spec.labelScale};
    fs.v = AxisSpec{spec.vLabel, f.v0, f.v1, false, spec.labelScale};
    ColourBarSpec bar;
    bar.map = spec.map;
    bar.min = range.min;
    bar.max = range.max;
    bar.label = spec.valueLabel;
    fs.colourBar = bar;
    fs.notes = spec.notes;
    if (range.missing) fs.notes.push_back("grey: no data");
    const ArrowKey key = arrowKey(spec, f, arrows, scale);
    if (key.shown) {
        fs.notes.push_back("arrow scale:");
        fs.noteExtraWidth =
            12 + static_cast<int>(std::ceil(key.pixels)) + 8 +
            static_cast<int>(std::ceil(Font::regular().width(key.text, fs.noteFontSize)));
    }

    ImageFigure fig = composeImageFigure(picture, fs);
    if (key.pixels > 0) drawArrows(fig, fs, arrows, key, spec.arrowColour);
    return std::move(fig.canvas);
}

void writeFieldMapPng(const FieldMapSpec& spec, const ScalarField2D& field,
                      const std::vector<Arrow>& arrows, const std::filesystem::path& path) {
    writePng(renderFieldMap(spec, field, arrows), path);
}

}  // namespace sdfdem
