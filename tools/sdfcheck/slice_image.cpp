#include "tools/sdfcheck/slice_image.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>
#include <openvdb/tools/Interpolation.h>
#include <stb_image_write.h>
#include <stb_truetype.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/length_spec.h"
#include "tools/sdfcheck/mesh_comparison.h"

namespace sdfdem {

namespace {

using Rgb = std::array<unsigned char, 3>;

struct Image {
    int width, height;
    std::vector<unsigned char> pixels;
    Image(int w, int h) : width(w), height(h), pixels(std::size_t(w) * h * 3, 255) {}
    void set(int x, int y, const Rgb& c, double alpha = 1.0) {
        if (x < 0 || y < 0 || x >= width || y >= height) return;
        unsigned char* p = &pixels[(std::size_t(y) * width + x) * 3];
        for (int k = 0; k < 3; ++k) p[k] = static_cast<unsigned char>(p[k] * (1 - alpha) + c[k] * alpha);
    }
    void rect(int x0, int y0, int x1, int y1, const Rgb& c, double alpha = 1.0) {
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) set(x, y, c, alpha);
    }
};

// Diverging map (ColorBrewer RdBu, reversed): t = −1 dark blue, 0 near white, +1 dark red.
Rgb diverging(double t) {
    static const double stops[5] = {-1.0, -0.5, 0.0, 0.5, 1.0};
    static const Rgb colours[5] = {{{5, 48, 97}}, {{67, 147, 195}}, {{247, 247, 247}},
                                   {{214, 96, 77}}, {{103, 0, 31}}};
    t = std::clamp(t, -1.0, 1.0);
    int k = 0;
    while (k < 3 && t > stops[k + 1]) ++k;
    const double f = (t - stops[k]) / (stops[k + 1] - stops[k]);
    Rgb c;
    for (int i = 0; i < 3; ++i)
        c[i] = static_cast<unsigned char>(colours[k][i] + f * (colours[k + 1][i] - colours[k][i]));
    return c;
}

// Text in DejaVu Sans (Debian fonts-dejavu-core); without the font the picture has no text.
class Font {
public:
    Font() {
        for (const char* path : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                                 "/usr/share/fonts/TTF/DejaVuSans.ttf"}) {
            std::ifstream in(path, std::ios::binary);
            if (!in) continue;
            data_.assign(std::istreambuf_iterator<char>(in), {});
            if (stbtt_InitFont(&info_, reinterpret_cast<unsigned char*>(data_.data()), 0)) {
                ok_ = true;
                break;
            }
        }
    }
    bool ok() const { return ok_; }

    /// Draws UTF-8 text with its baseline at y; returns the width in pixels.
    int draw(Image& img, int x, int y, const std::string& text, float size, bool measureOnly = false) {
        if (!ok_) return 0;
        const float scale = stbtt_ScaleForPixelHeight(&info_, size);
        int pen = x;
        for (std::size_t i = 0; i < text.size();) {
            const int cp = decode(text, i);
            int advance, lsb, x0, y0, x1, y1;
            stbtt_GetCodepointHMetrics(&info_, cp, &advance, &lsb);
            stbtt_GetCodepointBitmapBox(&info_, cp, scale, scale, &x0, &y0, &x1, &y1);
            if (!measureOnly && x1 > x0 && y1 > y0) {
                std::vector<unsigned char> glyph(std::size_t(x1 - x0) * (y1 - y0));
                stbtt_MakeCodepointBitmap(&info_, glyph.data(), x1 - x0, y1 - y0, x1 - x0, scale,
                                          scale, cp);
                for (int gy = 0; gy < y1 - y0; ++gy)
                    for (int gx = 0; gx < x1 - x0; ++gx)
                        img.set(pen + x0 + gx, y + y0 + gy, {{0, 0, 0}},
                                glyph[std::size_t(gy) * (x1 - x0) + gx] / 255.0);
            }
            pen += static_cast<int>(advance * scale + 0.5f);
        }
        return pen - x;
    }

private:
    static int decode(const std::string& s, std::size_t& i) {
        const auto c = static_cast<unsigned char>(s[i]);
        int cp = c, extra = 0;
        if (c >= 0xF0) cp = c & 0x07, extra = 3;
        else if (c >= 0xE0) cp = c & 0x0F, extra = 2;
        else if (c >= 0xC0) cp = c & 0x1F, extra = 1;
        ++i;
        for (int k = 0; k < extra && i < s.size(); ++k, ++i) cp = (cp << 6) | (s[i] & 0x3F);
        return cp;
    }
    std::vector<char> data_;
    stbtt_fontinfo info_{};
    bool ok_ = false;
};

const char* kAxisNames = "xyz";

}  // namespace

SliceSpec parseSlice(const std::string& text) {
    const auto eq = text.find('=');
    if (eq != 1 || (text[0] != 'x' && text[0] != 'y' && text[0] != 'z')) {
        throw UsageError(fmt::format("--slice '{}' is not AXIS=POSITION", text),
                         "write e.g. --slice z=0.012 (metres) or --slice x=-3.5mm");
    }
    SliceSpec s;
    s.axis = text[0] - 'x';
    s.positionM = parseLength(text.substr(2), "--slice " + text, "m").value;
    s.text = text;
    return s;
}

std::string sliceFileName(const std::string& gridName, const SliceSpec& slice) {
    std::string pos = fmt::format("{:.3f}", slice.positionM * 1e3);
    for (char& c : pos)
        if (c == '-') c = 'm';
    return fmt::format("{}_{}{}mm.png", gridName.empty() ? "grid" : gridName, kAxisNames[slice.axis], pos);
}

void writeSlicePng(const WallGrid& wall, const SliceSpec& slice, const MeshComparison* comparison,
                   double toleranceM, const std::filesystem::path& path) {
    const openvdb::FloatGrid& grid = *wall.grid;
    const double h = wall.voxelM;
    const int a = slice.axis, u = (a + 1) % 3, v = (a + 2) % 3;
    // In-plane axes in ascending order (x before y before z) for a conventional picture.
    const int first = std::min(u, v), second = std::max(u, v);
    const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
    const openvdb::Vec3d lo = grid.indexToWorld(box.min()), hi = grid.indexToWorld(box.max());
    if (slice.positionM < lo[a] - h || slice.positionM > hi[a] + h) {
        throw UsageError(fmt::format("--slice {}: the plane misses the grid, whose active voxels "
                                     "span {} = {:.6g} … {:.6g} m",
                                     slice.text, kAxisNames[a], lo[a], hi[a]),
                         "choose a position inside that range");
    }
    const double u0 = lo[first] - 2 * h, u1 = hi[first] + 2 * h;
    const double v0 = lo[second] - 2 * h, v1 = hi[second] + 2 * h;
    // Two pixels per voxel, at most 1200 on the longer side.
    const double pixel = std::max(h / 2.0, std::max(u1 - u0, v1 - v0) / 1200.0);
    const int pw = std::max(1, static_cast<int>(std::ceil((u1 - u0) / pixel)));
    const int ph = std::max(1, static_cast<int>(std::ceil((v1 - v0) / pixel)));
    const int left = 90, right = 130, top = 50, bottom = 60;
    Image img(left + pw + right, top + ph + bottom);

    const double range = std::max(std::abs(static_cast<double>(grid.background())), wall.interiorBandM);
    std::vector<float> field(std::size_t(pw) * ph);
    openvdb::tools::GridSampler<openvdb::FloatGrid, openvdb::tools::BoxSampler> sampler(grid);
    for (int y = 0; y < ph; ++y)
        for (int x = 0; x < pw; ++x) {
            openvdb::Vec3d w;
            w[a] = slice.positionM;
            w[first] = u0 + (x + 0.5) * pixel;
            w[second] = v1 - (y + 0.5) * pixel;  // image rows run downwards
            const float value = sampler.wsSample(w);
            field[std::size_t(y) * pw + x] = value;
            img.set(left + x, top + y, std::isfinite(value) ? diverging(value / range) : Rgb{{0, 255, 0}});
        }
    for (int y = 0; y < ph; ++y)
        for (int x = 0; x < pw; ++x) {
            const float f = field[std::size_t(y) * pw + x];
            const bool edge = (x + 1 < pw && (f < 0) != (field[std::size_t(y) * pw + x + 1] < 0)) ||
                              (y + 1 < ph && (f < 0) != (field[std::size_t(y + 1) * pw + x] < 0));
            if (edge) img.set(left + x, top + y, {{0, 0, 0}});
        }

    std::size_t overlaid = 0;
    if (comparison) {
        const int layer = static_cast<int>(std::lround(slice.positionM / h));
        for (const auto& [ijk, error] : comparison->errors) {
            if (ijk[a] != layer) continue;
            const bool bad = std::abs(error) > toleranceM;
            if (!bad) continue;
            const float value = grid.tree().getValue(ijk);
            const double exact = value - error;
            const bool signError = (value < 0) != (exact < 0);
            const openvdb::Vec3d w = grid.indexToWorld(ijk);
            const int cx = left + static_cast<int>((w[first] - u0) / pixel);
            const int cy = top + static_cast<int>((v1 - w[second]) / pixel);
            const int r = std::max(1, static_cast<int>(0.5 * h / pixel));
            img.rect(cx - r, cy - r, cx + r + 1, cy + r + 1,
                     signError ? Rgb{{255, 0, 255}} : Rgb{{0, 200, 0}}, 0.85);
            ++overlaid;
        }
    }

    // Frame, colour bar and text.
    for (int x = left - 1; x <= left + pw; ++x) img.set(x, top - 1, {{0, 0, 0}}), img.set(x, top + ph, {{0, 0, 0}});
    for (int y = top - 1; y <= top + ph; ++y) img.set(left - 1, y, {{0, 0, 0}}), img.set(left + pw, y, {{0, 0, 0}});
    const int barX = left + pw + 25, barW = 20, barTop = top, barH = std::max(60, std::min(ph, 400));
    for (int y = 0; y < barH; ++y)
        img.rect(barX, barTop + y, barX + barW, barTop + y + 1, diverging(1.0 - 2.0 * y / (barH - 1)));
    Font font;
    const float small = 14, large = 17;
    for (int k = 0; k <= 4; ++k) {
        const double value = range * (1.0 - k / 2.0);
        const int y = barTop + static_cast<int>(k / 4.0 * (barH - 1));
        img.rect(barX + barW, y, barX + barW + 5, y + 1, {{0, 0, 0}});
        font.draw(img, barX + barW + 8, y + 5, fmt::format("{:+.3g}", value * 1e3), small);
    }
    font.draw(img, barX - 5, barTop + barH + 20, "φ (mm)", small);
    font.draw(img, 10, 30,
              fmt::format("grid '{}'   {} = {:.4g} mm   voxel {:.4g} mm", wall.name, kAxisNames[a],
                          slice.positionM * 1e3, h * 1e3),
              large);
    const std::string uLabel = fmt::format("{} (mm)", kAxisNames[first]);
    const std::string vLabel = fmt::format("{} (mm)", kAxisNames[second]);
    font.draw(img, left, top + ph + 20, fmt::format("{:.4g}", u0 * 1e3), small);
    const std::string uMax = fmt::format("{:.4g}", u1 * 1e3);
    font.draw(img, left + pw - font.draw(img, 0, 0, uMax, small, true), top + ph + 20, uMax, small);
    font.draw(img, left + pw / 2 - 20, top + ph + 42, uLabel, small);
    font.draw(img, 8, top + 12, fmt::format("{:.4g}", v1 * 1e3), small);
    font.draw(img, 8, top + ph, fmt::format("{:.4g}", v0 * 1e3), small);
    font.draw(img, 8, top + ph / 2, vLabel, small);
    if (comparison)
        font.draw(img, left, img.height - 6,
                  fmt::format("black: φ = 0   green: |error| > {:.2g} mm   magenta: sign error   "
                              "({} voxels marked)",
                              toleranceM * 1e3, overlaid),
                  small);

    AtomicFile out(path);
    if (!stbi_write_png(out.tempPath().c_str(), img.width, img.height, 3, img.pixels.data(),
                        img.width * 3))
        throw InputError(fmt::format("cannot write the picture '{}'", path.string()));
    out.commit();
}

}  // namespace sdfdem
