#include "imaging/text.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <vector>

#include <stb_truetype.h>

namespace sdfdem {

namespace {

// Next code point of a UTF-8 string; malformed bytes come out as themselves.
int decodeUtf8(const std::string& s, std::size_t& i) {
    const auto c = static_cast<unsigned char>(s[i]);
    int cp = c, extra = 0;
    if (c >= 0xF0) {
        cp = c & 0x07, extra = 3;
    } else if (c >= 0xE0) {
        cp = c & 0x0F, extra = 2;
    } else if (c >= 0xC0) {
        cp = c & 0x1F, extra = 1;
    }
    ++i;
    for (int k = 0; k < extra && i < s.size(); ++k, ++i) cp = (cp << 6) | (s[i] & 0x3F);
    return cp;
}

std::vector<int> codePoints(const std::string& s) {
    std::vector<int> cps;
    for (std::size_t i = 0; i < s.size();) cps.push_back(decodeUtf8(s, i));
    return cps;
}

}  // namespace

struct Font::Impl {
    std::vector<unsigned char> data;
    stbtt_fontinfo info{};
    bool ok = false;
    int ascent = 0, descent = 0, lineGap = 0;  // font units
    int digitTop = 0;                          // font units above the baseline
};

Font::Font(const char* fileName) : impl_(std::make_unique<Impl>()) {
    for (const char* dir : {"/usr/share/fonts/truetype/dejavu/", "/usr/share/fonts/TTF/",
                            "/usr/share/fonts/dejavu/"}) {
        std::ifstream in(std::string(dir) + fileName, std::ios::binary);
        if (!in) continue;
        impl_->data.assign(std::istreambuf_iterator<char>(in), {});
        if (stbtt_InitFont(&impl_->info, impl_->data.data(), 0)) {
            impl_->ok = true;
            break;
        }
    }
    if (impl_->ok) {
        stbtt_GetFontVMetrics(&impl_->info, &impl_->ascent, &impl_->descent, &impl_->lineGap);
        int x0, y0, x1, y1;
        if (stbtt_GetCodepointBox(&impl_->info, '0', &x0, &y0, &x1, &y1)) impl_->digitTop = y1;
    }
}

Font::~Font() = default;

const Font& Font::regular() {
    static const Font font("DejaVuSans.ttf");
    return font;
}

const Font& Font::bold() {
    static const Font font("DejaVuSans-Bold.ttf");
    return font;
}

bool Font::available() const {
    return impl_->ok;
}

double Font::width(const std::string& utf8, double size) const {
    const std::vector<int> cps = codePoints(utf8);
    if (!impl_->ok) return 0.6 * size * static_cast<double>(cps.size());
    const float scale = stbtt_ScaleForPixelHeight(&impl_->info, static_cast<float>(size));
    double w = 0;
    for (std::size_t k = 0; k < cps.size(); ++k) {
        int advance, lsb;
        stbtt_GetCodepointHMetrics(&impl_->info, cps[k], &advance, &lsb);
        w += advance * scale;
        if (k + 1 < cps.size())
            w += stbtt_GetCodepointKernAdvance(&impl_->info, cps[k], cps[k + 1]) * scale;
    }
    return w;
}

double Font::ascent(double size) const {
    if (!impl_->ok) return 0.76 * size;
    return impl_->ascent * stbtt_ScaleForPixelHeight(&impl_->info, static_cast<float>(size));
}

double Font::descent(double size) const {
    if (!impl_->ok) return 0.24 * size;
    return -impl_->descent * stbtt_ScaleForPixelHeight(&impl_->info, static_cast<float>(size));
}

double Font::digitHeight(double size) const {
    if (!impl_->ok) return 0.56 * size;
    return impl_->digitTop * stbtt_ScaleForPixelHeight(&impl_->info, static_cast<float>(size));
}

void Font::draw(Canvas& canvas, double x, double y, const std::string& utf8,
                const TextStyle& style) const {
    if (!impl_->ok || utf8.empty()) return;
    const double w = width(utf8, style.size);
    const double alongOffset = style.h == HAlign::Left     ? 0.0
                               : style.h == HAlign::Centre ? 0.5 * w
                                                           : w;
    const double acrossOffset = style.v == VAlign::Baseline ? 0.0
                                : style.v == VAlign::Top    ? ascent(style.size)
                                : style.v == VAlign::Middle ? 0.5 * digitHeight(style.size)
                                                            : -descent(style.size);

    // Set the line into a coverage buffer first, then copy it onto the canvas upright or
    // rotated: one glyph path for both orientations.
    const float scale = stbtt_ScaleForPixelHeight(&impl_->info, static_cast<float>(style.size));
    const int base = static_cast<int>(std::ceil(ascent(style.size))) + 1;  // baseline row
    const int bufH = base + static_cast<int>(std::ceil(descent(style.size))) + 2;
    const int bufW = static_cast<int>(std::ceil(w)) + 4;
    std::vector<float> cover(std::size_t(bufW) * bufH, 0.0f);

    // Horizontal text keeps its sub-pixel start so that centred labels really are centred.
    const double startX = style.vertical ? 0.0 : x - alongOffset;
    const double frac = startX - std::floor(startX);
    double pen = 1.0 + frac;
    const std::vector<int> cps = codePoints(utf8);
    std::vector<unsigned char> glyph;
    for (std::size_t k = 0; k < cps.size(); ++k) {
        const int cp = cps[k];
        const float shift = static_cast<float>(pen - std::floor(pen));
        int x0, y0, x1, y1;
        stbtt_GetCodepointBitmapBoxSubpixel(&impl_->info, cp, scale, scale, shift, 0.0f, &x0, &y0,
                                            &x1, &y1);
        const int gw = x1 - x0, gh = y1 - y0;
        if (gw > 0 && gh > 0) {
            glyph.assign(std::size_t(gw) * gh, 0);
            stbtt_MakeCodepointBitmapSubpixel(&impl_->info, glyph.data(), gw, gh, gw, scale, scale,
                                              shift, 0.0f, cp);
            const int ox = static_cast<int>(std::floor(pen)) + x0, oy = base + y0;
            for (int gy = 0; gy < gh; ++gy)
                for (int gx = 0; gx < gw; ++gx) {
                    const int bx = ox + gx, by = oy + gy;
                    if (bx < 0 || by < 0 || bx >= bufW || by >= bufH) continue;
                    float& c = cover[std::size_t(by) * bufW + bx];
                    c = std::min(1.0f, c + glyph[std::size_t(gy) * gw + gx] / 255.0f);
                }
        }
        int advance, lsb;
        stbtt_GetCodepointHMetrics(&impl_->info, cp, &advance, &lsb);
        pen += advance * scale;
        if (k + 1 < cps.size())
            pen += stbtt_GetCodepointKernAdvance(&impl_->info, cp, cps[k + 1]) * scale;
    }

    if (!style.vertical) {
        const int originX = static_cast<int>(std::floor(startX)) - 1;
        const int originY = static_cast<int>(std::lround(y + acrossOffset)) - base;
        for (int by = 0; by < bufH; ++by)
            for (int bx = 0; bx < bufW; ++bx) {
                const float c = cover[std::size_t(by) * bufW + bx];
                if (c > 0) canvas.blend(originX + bx, originY + by, style.colour, c);
            }
        return;
    }
    // Rotated a quarter turn counter-clockwise: buffer column i goes up the canvas, buffer
    // row j (downwards in the glyphs) goes to the right.
    const int startY = static_cast<int>(std::lround(y + alongOffset));
    const int originX = static_cast<int>(std::lround(x + acrossOffset)) - base;
    for (int by = 0; by < bufH; ++by)
        for (int bx = 0; bx < bufW; ++bx) {
            const float c = cover[std::size_t(by) * bufW + bx];
            if (c > 0) canvas.blend(originX + by, startY - (bx - 1), style.colour, c);
        }
}

std::string withMinusSign(std::string text) {
    std::string out;
    out.reserve(text.size() + 4);
    for (std::size_t i = 0; i < text.size(); ++i) {
        // Only a '-' that starts a number (not an exponent's "e-" nor a hyphenated word).
        const bool numberFollows =
            i + 1 < text.size() &&
            (std::isdigit(static_cast<unsigned char>(text[i + 1])) || text[i + 1] == '.');
        const bool wordBefore = i > 0 && std::isalpha(static_cast<unsigned char>(text[i - 1]));
        if (text[i] == '-' && numberFollows && !wordBefore) {
            out += "\u2212";
        } else {
            out += text[i];
        }
    }
    return out;
}

}  // namespace sdfdem
