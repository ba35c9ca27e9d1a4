#include "imaging/canvas.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace sdfdem {

namespace {

// Every pixel write goes through here: truncating after +0.5 rounds like lround, without the
// library call.
std::uint8_t channel(double a, double b, double t) {
    return static_cast<std::uint8_t>(std::clamp(a + (b - a) * t, 0.0, 255.0) + 0.5);
}

// Distance from p to the segment a–b.
double segmentDistance(double px, double py, double ax, double ay, double bx, double by) {
    const double dx = bx - ax, dy = by - ay;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    const double ex = px - (ax + t * dx), ey = py - (ay + t * dy);
    return std::sqrt(ex * ex + ey * ey);
}

}  // namespace

Rgb mix(const Rgb& a, const Rgb& b, double t) {
    return {channel(a.r, b.r, t), channel(a.g, b.g, t), channel(a.b, b.b, t)};
}

Canvas::Canvas(int width, int height, Rgb background)
    : width_(width), height_(height), clipX1_(width), clipY1_(height) {
    SDFDEM_ASSERT(width > 0 && height > 0, "a canvas needs a positive size");
    pixels_.resize(std::size_t(width) * height * 3);
    for (std::size_t i = 0; i < pixels_.size(); i += 3) {
        pixels_[i] = background.r;
        pixels_[i + 1] = background.g;
        pixels_[i + 2] = background.b;
    }
}

Rgb Canvas::at(int x, int y) const {
    SDFDEM_ASSERT(x >= 0 && y >= 0 && x < width_ && y < height_, "pixel outside the canvas");
    const std::uint8_t* p = &pixels_[(std::size_t(y) * width_ + x) * 3];
    return {p[0], p[1], p[2]};
}

void Canvas::setClip(int x0, int y0, int x1, int y1) {
    clipX0_ = std::clamp(x0, 0, width_);
    clipY0_ = std::clamp(y0, 0, height_);
    clipX1_ = std::clamp(x1, clipX0_, width_);
    clipY1_ = std::clamp(y1, clipY0_, height_);
}

void Canvas::resetClip() {
    setClip(0, 0, width_, height_);
}

void Canvas::blend(int x, int y, const Rgb& c, double alpha) {
    if (x < clipX0_ || y < clipY0_ || x >= clipX1_ || y >= clipY1_ || !(alpha > 0)) return;
    alpha = std::min(alpha, 1.0);
    std::uint8_t* p = &pixels_[(std::size_t(y) * width_ + x) * 3];
    p[0] = channel(p[0], c.r, alpha);
    p[1] = channel(p[1], c.g, alpha);
    p[2] = channel(p[2], c.b, alpha);
}

void Canvas::fillRect(int x0, int y0, int x1, int y1, const Rgb& c, double alpha) {
    for (int y = std::max(y0, clipY0_); y < std::min(y1, clipY1_); ++y)
        for (int x = std::max(x0, clipX0_); x < std::min(x1, clipX1_); ++x) blend(x, y, c, alpha);
}

void Canvas::strokeRect(int x0, int y0, int x1, int y1, const Rgb& c) {
    fillRect(x0, y0, x1, y0 + 1, c);
    fillRect(x0, y1 - 1, x1, y1, c);
    fillRect(x0, y0 + 1, x0 + 1, y1 - 1, c);
    fillRect(x1 - 1, y0 + 1, x1, y1 - 1, c);
}

void Canvas::line(double x0, double y0, double x1, double y1, double width, const Rgb& c,
                  double alpha) {
    if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1))
        return;
    // Coverage from the distance of each pixel centre to the segment: a one-pixel ramp at the
    // edge is what makes thin lines look smooth without a full rasteriser.
    const double half = 0.5 * width;
    const int xa = std::max(clipX0_, static_cast<int>(std::floor(std::min(x0, x1) - half - 1)));
    const int xb = std::min(clipX1_ - 1, static_cast<int>(std::ceil(std::max(x0, x1) + half + 1)));
    const int ya = std::max(clipY0_, static_cast<int>(std::floor(std::min(y0, y1) - half - 1)));
    const int yb = std::min(clipY1_ - 1, static_cast<int>(std::ceil(std::max(y0, y1) + half + 1)));
    for (int y = ya; y <= yb; ++y)
        for (int x = xa; x <= xb; ++x) {
            const double d = segmentDistance(x + 0.5, y + 0.5, x0, y0, x1, y1);
            const double cover = std::clamp(half + 0.5 - d, 0.0, 1.0);
            if (cover > 0) blend(x, y, c, cover * alpha);
        }
}

void Canvas::polyline(const std::vector<PixelPoint>& points, double width, const Rgb& c,
                      double dashLength) {
    if (dashLength <= 0) {
        for (std::size_t i = 1; i < points.size(); ++i)
            line(points[i - 1].x, points[i - 1].y, points[i].x, points[i].y, width, c);
        return;
    }
    // The dash pattern runs on along the whole polyline, so short segments (a sampled curve)
    // still show dashes rather than one dash per segment.
    double phase = 0;  // distance travelled within the current dash + gap period
    for (std::size_t i = 1; i < points.size(); ++i) {
        const PixelPoint a = points[i - 1], b = points[i];
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        double s = 0;
        while (s < len) {
            const double inPeriod = std::fmod(phase, 2 * dashLength);
            const bool on = inPeriod < dashLength;
            const double step = std::min(len - s, (on ? dashLength : 2 * dashLength) - inPeriod);
            if (on) {
                const double t0 = s / len, t1 = (s + step) / len;
                line(a.x + t0 * (b.x - a.x), a.y + t0 * (b.y - a.y), a.x + t1 * (b.x - a.x),
                     a.y + t1 * (b.y - a.y), width, c);
            }
            s += step;
            phase += step;
        }
    }
}

void Canvas::disc(double cx, double cy, double radius, const Rgb& c, double alpha) {
    const int xa = std::max(clipX0_, static_cast<int>(std::floor(cx - radius - 1)));
    const int xb = std::min(clipX1_ - 1, static_cast<int>(std::ceil(cx + radius + 1)));
    const int ya = std::max(clipY0_, static_cast<int>(std::floor(cy - radius - 1)));
    const int yb = std::min(clipY1_ - 1, static_cast<int>(std::ceil(cy + radius + 1)));
    for (int y = ya; y <= yb; ++y)
        for (int x = xa; x <= xb; ++x) {
            const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
            const double cover = std::clamp(radius + 0.5 - d, 0.0, 1.0);
            if (cover > 0) blend(x, y, c, cover * alpha);
        }
}

void Canvas::circle(double cx, double cy, double radius, double width, const Rgb& c) {
    const double outer = radius + 0.5 * width;
    const int xa = std::max(clipX0_, static_cast<int>(std::floor(cx - outer - 1)));
    const int xb = std::min(clipX1_ - 1, static_cast<int>(std::ceil(cx + outer + 1)));
    const int ya = std::max(clipY0_, static_cast<int>(std::floor(cy - outer - 1)));
    const int yb = std::min(clipY1_ - 1, static_cast<int>(std::ceil(cy + outer + 1)));
    for (int y = ya; y <= yb; ++y)
        for (int x = xa; x <= xb; ++x) {
            const double d = std::abs(std::hypot(x + 0.5 - cx, y + 0.5 - cy) - radius);
            const double cover = std::clamp(0.5 * width + 0.5 - d, 0.0, 1.0);
            if (cover > 0) blend(x, y, c, cover);
        }
}

void Canvas::fillConvexPolygon(const std::vector<PixelPoint>& v, const Rgb& c, double alpha) {
    if (v.size() < 3) return;
    double minX = v[0].x, maxX = v[0].x, minY = v[0].y, maxY = v[0].y;
    for (const PixelPoint& p : v) {
        minX = std::min(minX, p.x), maxX = std::max(maxX, p.x);
        minY = std::min(minY, p.y), maxY = std::max(maxY, p.y);
    }
    // Signed area gives the winding, so a point is inside when it is on the same side of
    // every edge regardless of the order the caller listed the vertices in.
    double area2 = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const PixelPoint& a = v[i];
        const PixelPoint& b = v[(i + 1) % v.size()];
        area2 += a.x * b.y - b.x * a.y;
    }
    const double orient = area2 >= 0 ? 1.0 : -1.0;
    auto inside = [&](double x, double y) {
        for (std::size_t i = 0; i < v.size(); ++i) {
            const PixelPoint& a = v[i];
            const PixelPoint& b = v[(i + 1) % v.size()];
            if (orient * ((b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x)) < 0) return false;
        }
        return true;
    };
    const int xa = std::max(clipX0_, static_cast<int>(std::floor(minX)));
    const int xb = std::min(clipX1_ - 1, static_cast<int>(std::ceil(maxX)));
    const int ya = std::max(clipY0_, static_cast<int>(std::floor(minY)));
    const int yb = std::min(clipY1_ - 1, static_cast<int>(std::ceil(maxY)));
    for (int y = ya; y <= yb; ++y)
        for (int x = xa; x <= xb; ++x) {
            int hits = 0;
            for (int sy = 0; sy < 4; ++sy)
                for (int sx = 0; sx < 4; ++sx)
                    hits += inside(x + (sx + 0.5) / 4, y + (sy + 0.5) / 4);
            if (hits) blend(x, y, c, alpha * hits / 16.0);
        }
}

void Canvas::arrow(double x0, double y0, double x1, double y1, double width, double headLength,
                   const Rgb& c) {
    const double len = std::hypot(x1 - x0, y1 - y0);
    if (!(len > 0)) return;
    const double ux = (x1 - x0) / len, uy = (y1 - y0) / len;
    // A short arrow keeps a head in proportion rather than one longer than its shaft.
    const double head = std::min(headLength, 0.6 * len);
    const double bx = x1 - head * ux, by = y1 - head * uy;
    line(x0, y0, bx, by, width, c);
    const double halfWidth = 0.45 * head + 0.5 * width;
    fillConvexPolygon({{x1, y1},
                       {bx - halfWidth * uy, by + halfWidth * ux},
                       {bx + halfWidth * uy, by - halfWidth * ux}},
                      c);
}

void Canvas::blit(const Canvas& src, int x, int y) {
    for (int j = 0; j < src.height(); ++j)
        for (int i = 0; i < src.width(); ++i) set(x + i, y + j, src.at(i, j));
}

}  // namespace sdfdem
