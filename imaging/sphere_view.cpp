#include "imaging/sphere_view.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <limits>
#include <optional>

#include "core/error.h"
#include "imaging/figure.h"
#include "imaging/png_file.h"

namespace sdfdem {

namespace {

constexpr int kSub = SilhouetteMask::kSub;
constexpr std::uint16_t kFull = 0xFFFF;
static_assert(kSub * kSub == 16, "one 16-bit word of sub-samples per pixel");

struct Projected {
    double u, v, depth;
};

Projected project(ViewAxis look, const std::array<double, 3>& c) {
    switch (look) {
        case ViewAxis::PlusX:
            return {c[1], c[2], c[0]};
        case ViewAxis::MinusX:
            return {c[1], c[2], -c[0]};
        case ViewAxis::PlusY:
            return {c[0], c[2], c[1]};
        case ViewAxis::MinusY:
            return {c[0], c[2], -c[1]};
        case ViewAxis::PlusZ:
            return {c[0], c[1], c[2]};
        case ViewAxis::MinusZ:
            return {c[0], c[1], -c[2]};
    }
    return {c[0], c[2], c[1]};
}

int pixelCount(double extent, double pixel) {
    // The tolerance keeps an exact multiple (0.06 / 0.0005) from gaining a column to rounding.
    return std::max(1, static_cast<int>(std::ceil(extent / pixel - 1e-6)));
}

// The sub-samples of pixel (i, j) the disc of centre (cx, cy), radius² R2 (pixels) covers.
std::uint16_t discCoverage(int i, int j, double cx, double cy, double R2) {
    // Whole pixels inside or outside the disc need no sub-samples.
    const double nx = std::clamp(cx, double(i), i + 1.0) - cx;
    const double ny = std::clamp(cy, double(j), j + 1.0) - cy;
    if (nx * nx + ny * ny >= R2) return 0;
    const double fx = std::max(std::abs(i - cx), std::abs(i + 1 - cx));
    const double fy = std::max(std::abs(j - cy), std::abs(j + 1 - cy));
    if (fx * fx + fy * fy <= R2) return kFull;
    std::uint16_t m = 0;
    for (int sy = 0; sy < kSub; ++sy) {
        const double dy = j + (sy + 0.5) / kSub - cy;
        for (int sx = 0; sx < kSub; ++sx) {
            const double dx = i + (sx + 0.5) / kSub - cx;
            if (dx * dx + dy * dy < R2) m |= std::uint16_t(1u << (sy * kSub + sx));
        }
    }
    return m;
}

// Per pixel, the nearest sphere surface so far: its depth, the sphere, its shading.
struct DepthBuffer {
    std::vector<double> depth;
    std::vector<std::int32_t> owner;
    std::vector<float> shade;

    explicit DepthBuffer(std::size_t pixels)
        : depth(pixels, std::numeric_limits<double>::infinity()),
          owner(pixels, -1),
          shade(pixels, 1.0f) {}
};

// Light from the upper left, towards the scene: balls read as balls and touching spheres of
// one colour stay apart.
const double kLightNorm = std::sqrt(0.35 * 0.35 + 0.45 * 0.45 + 1.0);
const double kLightX = -0.35 / kLightNorm;
const double kLightY = -0.45 / kLightNorm;
const double kLightZ = 1.0 / kLightNorm;

// Lambertian shading, 0.5 + 0.5 max(0, n·l), of a ball at offset (dx, dy) pixels from its
// centre, radius R pixels.
float ballShade(double dx, double dy, double R) {
    const double inv = 1.0 / std::max(R, 1e-12);
    double ex = dx * inv, ey = dy * inv;
    const double e2 = ex * ex + ey * ey;
    if (e2 > 1) ex /= std::sqrt(e2), ey /= std::sqrt(e2);
    const double ez = std::sqrt(std::max(0.0, 1.0 - ex * ex - ey * ey));
    const double diffuse = std::max(0.0, ex * kLightX + ey * kLightY + ez * kLightZ);
    return static_cast<float>(0.5 + 0.5 * diffuse);
}

// Sphere k, projected to p, into the mask and (when given) the depth buffer. (cx, cy) and R:
// its centre and radius in pixels.
void drawSphere(std::size_t k, const Projected& p, double cx, double cy, double R, double pixel,
                SilhouetteMask& mask, DepthBuffer* buffer) {
    const int w = mask.width, h = mask.height;
    const double R2 = R * R;
    const int i0 = std::max(0, static_cast<int>(std::floor(cx - R)));
    const int i1 = std::min(w - 1, static_cast<int>(std::floor(cx + R)));
    const int j0 = std::max(0, static_cast<int>(std::floor(cy - R)));
    const int j1 = std::min(h - 1, static_cast<int>(std::floor(cy + R)));
    for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
            const std::uint16_t m = discCoverage(i, j, cx, cy, R2);
            if (!m) continue;
            const std::size_t idx = std::size_t(j) * w + i;
            mask.bits[idx] |= m;
            if (!buffer) continue;
            // Depth of the sphere's front surface at the pixel centre (its rim when the
            // centre is outside the disc): a big sphere in front of a small one hides it
            // where its surface is nearer, not merely where its centre is.
            const double dx = i + 0.5 - cx, dy = j + 0.5 - cy;
            const double s2 = std::min(dx * dx + dy * dy, R2);
            const double depth = p.depth - std::sqrt(R2 - s2) * pixel;
            if (depth >= buffer->depth[idx]) continue;
            buffer->depth[idx] = depth;
            buffer->owner[idx] = static_cast<std::int32_t>(k);
            buffer->shade[idx] = ballShade(dx, dy, R);
        }
}

// Each covered pixel in its sphere's colour (by value, or the one colour), shaded, darker with
// depth (the depth cue over [dmin, dmax]) and blended with the background by its coverage.
void colourPixels(const SphereViewSpec& spec, const SphereSet& spheres, const DepthBuffer& buffer,
                  const std::vector<double>& centreDepth, double dmin, double dmax,
                  SphereView& view) {
    const SilhouetteMask& mask = view.mask;
    const double depthSpan = dmax > dmin ? dmax - dmin : 1.0;
    for (int j = 0; j < mask.height; ++j)
        for (int i = 0; i < mask.width; ++i) {
            const std::size_t idx = std::size_t(j) * mask.width + i;
            const std::int32_t k = buffer.owner[idx];
            if (k < 0) continue;
            Rgb base = spec.sphereColour;
            if (!spheres.values.empty()) {
                const double value = spheres.values[std::size_t(k)];
                base = std::isfinite(value)
                           ? spec.map.at(ColourMap::normalise(value, spec.valueMin, spec.valueMax))
                           : kNoDataColour;
            }
            const double cue =
                1.0 - spec.depthCue * (centreDepth[std::size_t(k)] - dmin) / depthSpan;
            const Rgb shaded = mix(kBlack, base, std::clamp(buffer.shade[idx] * cue, 0.0, 1.0));
            const double cover = std::bitset<16>(mask.bits[idx]).count() / 16.0;
            view.picture.set(i, j, mix(spec.background, shaded, cover));
        }
}

SphereView render(const SphereViewSpec& spec, const SphereSet& spheres, bool withColour) {
    SDFDEM_ASSERT(spec.pixel > 0 && spec.u1 > spec.u0 && spec.v1 > spec.v0,
                  "a sphere view needs a window and a positive pixel size");
    SDFDEM_ASSERT(spheres.radii.size() == spheres.centres.size(), "one radius per sphere");
    SDFDEM_ASSERT(spheres.values.empty() || spheres.values.size() == spheres.centres.size(),
                  "one value per sphere or none");
    const int w = pixelCount(spec.u1 - spec.u0, spec.pixel);
    const int h = pixelCount(spec.v1 - spec.v0, spec.pixel);
    SDFDEM_ASSERT(double(w) * h <= 1e8, "a sphere view of more than 10⁸ pixels");

    SphereView view{Canvas(withColour ? w : 1, withColour ? h : 1, spec.background), {}, 0};
    SilhouetteMask& mask = view.mask;
    mask.width = w;
    mask.height = h;
    mask.u0 = spec.u0;
    mask.v1 = spec.v1;
    mask.pixel = spec.pixel;
    mask.bits.assign(std::size_t(w) * h, 0);
    std::optional<DepthBuffer> buffer;
    if (withColour) buffer.emplace(mask.bits.size());

    std::vector<double> centreDepth(spheres.centres.size(), 0.0);
    double dmin = std::numeric_limits<double>::infinity(), dmax = -dmin;
    for (std::size_t k = 0; k < spheres.centres.size(); ++k) {
        const Projected p = project(spec.look, spheres.centres[k]);
        const double r = spheres.radii[k];
        if (!std::isfinite(p.u) || !std::isfinite(p.v) || !std::isfinite(p.depth) || !(r > 0))
            continue;
        if ((spec.depthMin && p.depth < *spec.depthMin) ||
            (spec.depthMax && p.depth > *spec.depthMax))
            continue;
        const double R = r / spec.pixel;
        const double cx = (p.u - spec.u0) / spec.pixel, cy = (spec.v1 - p.v) / spec.pixel;
        if (cx + R < 0 || cx - R > w || cy + R < 0 || cy - R > h) continue;
        ++view.drawn;
        centreDepth[k] = p.depth;
        dmin = std::min(dmin, p.depth), dmax = std::max(dmax, p.depth);
        drawSphere(k, p, cx, cy, R, spec.pixel, mask, buffer ? &*buffer : nullptr);
    }
    if (withColour) colourPixels(spec, spheres, *buffer, centreDepth, dmin, dmax, view);
    return view;
}

}  // namespace

ViewOutline rectangleOutline(double u0, double v0, double u1, double v1, Rgb colour, double width) {
    ViewOutline o;
    o.points = {{u0, v0}, {u1, v0}, {u1, v1}, {u0, v1}};
    o.closed = true;
    o.colour = colour;
    o.width = width;
    return o;
}

double SilhouetteMask::coverage(int i, int j) const {
    SDFDEM_ASSERT(i >= 0 && j >= 0 && i < width && j < height, "pixel outside the mask");
    return std::bitset<16>(bits[std::size_t(j) * width + i]).count() / 16.0;
}

SphereView renderSphereView(const SphereViewSpec& spec, const SphereSet& spheres) {
    return render(spec, spheres, true);
}

SilhouetteMask renderSilhouette(const SphereViewSpec& spec, const SphereSet& spheres) {
    return render(spec, spheres, false).mask;
}

Canvas sphereViewFigure(const SphereViewSpec& spec, const SphereView& view) {
    const SilhouetteMask& m = view.mask;
    ImageFigureSpec fs;
    fs.title = spec.title;
    fs.u = AxisSpec{spec.uLabel, m.u0, m.u0 + m.width * m.pixel, false, spec.labelScale};
    fs.v = AxisSpec{spec.vLabel, m.v1 - m.height * m.pixel, m.v1, false, spec.labelScale};
    if (!spec.valueLabel.empty()) {
        ColourBarSpec bar;
        bar.map = spec.map;
        bar.min = spec.valueMin;
        bar.max = spec.valueMax;
        bar.label = spec.valueLabel;
        fs.colourBar = bar;
    }
    fs.notes = spec.notes;
    ImageFigure fig = composeImageFigure(view.picture, fs);
    Canvas& c = fig.canvas;
    c.setClip(fig.frame.left, fig.frame.top, fig.frame.left + fig.frame.width,
              fig.frame.top + fig.frame.height);
    for (const ViewOutline& o : spec.outlines) {
        std::vector<PixelPoint> pts;
        for (const auto& p : o.points)
            pts.push_back({fig.frame.toPixelX(p[0]), fig.frame.toPixelY(p[1])});
        if (o.closed && !pts.empty()) pts.push_back(pts.front());
        // A light halo keeps a dark outline visible over dark spheres.
        c.polyline(pts, o.width + 2.0, kWhite);
        c.polyline(pts, o.width, o.colour);
    }
    c.resetClip();
    return std::move(fig.canvas);
}

SilhouetteMask writeSphereViewPng(const SphereViewSpec& spec, const SphereSet& spheres,
                                  const std::filesystem::path& path) {
    SphereView view = renderSphereView(spec, spheres);
    writePng(sphereViewFigure(spec, view), path);
    return std::move(view.mask);
}

double projectedArea(const SilhouetteMask& mask) {
    std::size_t covered = 0;
    for (std::uint16_t b : mask.bits) covered += std::bitset<16>(b).count();
    const double sub = mask.pixel / kSub;
    return static_cast<double>(covered) * sub * sub;
}

double projectedArea(const SilhouetteMask& mask, double u0, double u1, double v0, double v1) {
    std::size_t covered = 0;
    const double sub = mask.pixel / kSub;
    for (int j = 0; j < mask.height; ++j)
        for (int sy = 0; sy < kSub; ++sy) {
            const double v = mask.v1 - (j * kSub + sy + 0.5) * sub;
            if (v < v0 || v > v1) continue;
            for (int i = 0; i < mask.width; ++i) {
                const std::uint16_t b = mask.bits[std::size_t(j) * mask.width + i];
                if (!b) continue;
                for (int sx = 0; sx < kSub; ++sx) {
                    const double u = mask.u0 + (i * kSub + sx + 0.5) * sub;
                    covered += u >= u0 && u <= u1 && (b >> (sy * kSub + sx) & 1u);
                }
            }
        }
    return static_cast<double>(covered) * sub * sub;
}

SurfaceProfile surfaceProfile(const SilhouetteMask& mask) {
    SurfaceProfile p;
    p.u.resize(std::size_t(mask.width));
    p.h.assign(std::size_t(mask.width), std::nan(""));
    const double sub = mask.pixel / kSub;
    for (int i = 0; i < mask.width; ++i) {
        p.u[std::size_t(i)] = mask.uCentre(i);
        for (int j = 0; j < mask.height; ++j) {
            const std::uint16_t b = mask.bits[std::size_t(j) * mask.width + i];
            if (!b) continue;
            int sy = 0;
            while (sy < kSub && !((b >> (sy * kSub)) & 0xFu)) ++sy;
            p.h[std::size_t(i)] = mask.v1 - (j * kSub + sy) * sub;
            break;
        }
    }
    return p;
}

}  // namespace sdfdem
