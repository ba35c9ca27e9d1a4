// An RGB raster to draw the project's pictures on: pixels, alpha blending, anti-aliased lines,
// discs, convex polygons and arrows, a clip rectangle. Coordinates are pixels with (0, 0) the
// top-left corner of the top-left pixel, so pixel (i, j) covers [i, i+1) × [j, j+1) and its
// centre is (i + 0.5, j + 0.5); fractional coordinates draw with sub-pixel precision.
//
// Example:
//   Canvas c(400, 300);                                   // white
//   c.fillRect(10, 10, 100, 50, Rgb{255, 0, 0});
//   c.line(0, 0, 399.5, 299.5, 2.0, kBlack);              // 2 px wide, anti-aliased
//   c.disc(200, 150, 6.0, Rgb{0, 0, 255});
//   writePng(c, "out.png");                               // imaging/png_file.h
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace sdfdem {

/// An 8-bit sRGB colour.
struct Rgb {
    std::uint8_t r = 0, g = 0, b = 0;
    friend bool operator==(const Rgb& a, const Rgb& c) {
        return a.r == c.r && a.g == c.g && a.b == c.b;
    }
    friend bool operator!=(const Rgb& a, const Rgb& c) { return !(a == c); }
};

inline constexpr Rgb kBlack{0, 0, 0};
inline constexpr Rgb kWhite{255, 255, 255};

/// Linear mix of two colours: t = 0 gives a, t = 1 gives b.
Rgb mix(const Rgb& a, const Rgb& b, double t);

/// A point in canvas pixels (x right, y down).
struct PixelPoint {
    double x = 0, y = 0;
};

class Canvas {
  public:
    /// @param width, height  in pixels (both > 0)
    /// @param background     the initial colour of every pixel
    Canvas(int width, int height, Rgb background = kWhite);

    int width() const { return width_; }
    int height() const { return height_; }
    /// Row-major RGB bytes, top row first: what a PNG encoder wants.
    const std::vector<std::uint8_t>& pixels() const { return pixels_; }
    Rgb at(int x, int y) const;

    /// Restricts drawing to [x0, x1) × [y0, y1) (clamped to the canvas); resetClip() undoes it.
    void setClip(int x0, int y0, int x1, int y1);
    void resetClip();

    /// Blends colour c over pixel (x, y) with opacity alpha ∈ [0, 1]; outside the clip: nothing.
    void blend(int x, int y, const Rgb& c, double alpha = 1.0);
    void set(int x, int y, const Rgb& c) { blend(x, y, c, 1.0); }

    /// Fills the pixels [x0, x1) × [y0, y1).
    void fillRect(int x0, int y0, int x1, int y1, const Rgb& c, double alpha = 1.0);
    /// A one-pixel-wide rectangle outline whose outer edge is [x0, x1) × [y0, y1).
    void strokeRect(int x0, int y0, int x1, int y1, const Rgb& c);

    /// A straight segment of the given width (pixels) with round caps, anti-aliased.
    void line(double x0, double y0, double x1, double y1, double width, const Rgb& c,
              double alpha = 1.0);
    /// Connected segments; with dashLength > 0 drawn dashed (dash and gap of that length).
    void polyline(const std::vector<PixelPoint>& points, double width, const Rgb& c,
                  double dashLength = 0.0);
    /// A filled disc, anti-aliased.
    void disc(double cx, double cy, double radius, const Rgb& c, double alpha = 1.0);
    /// A circle outline of the given line width, anti-aliased.
    void circle(double cx, double cy, double radius, double width, const Rgb& c);
    /// A filled convex polygon (vertices in either order), anti-aliased by 4 × 4 supersampling.
    void fillConvexPolygon(const std::vector<PixelPoint>& vertices, const Rgb& c,
                           double alpha = 1.0);
    /// An arrow from (x0, y0) to its tip (x1, y1) with a filled head of length headLength.
    void arrow(double x0, double y0, double x1, double y1, double width, double headLength,
               const Rgb& c);

    /// Copies `src` with its top-left corner at (x, y).
    void blit(const Canvas& src, int x, int y);

  private:
    int width_, height_;
    std::vector<std::uint8_t> pixels_;
    int clipX0_ = 0, clipY0_ = 0, clipX1_, clipY1_;
};

}  // namespace sdfdem
