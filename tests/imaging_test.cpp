// The pictures library: measurements from rendered silhouettes against known answers (one
// layer of spheres, the union of overlapping ones), the surface profile, the z-buffer, nice
// ticks, and PNGs that are re-read with stb_image and inspected where axes, colour bars and
// data must be.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <stb_image.h>

#include "core/error.h"
#include "imaging/canvas.h"
#include "imaging/colormap.h"
#include "imaging/field_map.h"
#include "imaging/plot.h"
#include "imaging/png_file.h"
#include "imaging/sphere_view.h"
#include "imaging/text.h"
#include "imaging/ticks.h"

namespace fs = std::filesystem;
using namespace sdfdem;

namespace {

constexpr double kPi = 3.14159265358979323846;

fs::path freshDir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / "sdfdem_imaging_test" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// A PNG read back as RGB.
struct Png {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
    Rgb at(int x, int y) const {
        const unsigned char* p = &rgb[(std::size_t(y) * width + x) * 3];
        return {p[0], p[1], p[2]};
    }
};

Png readPng(const fs::path& path) {
    Png png;
    int n = 0;
    unsigned char* px = stbi_load(path.c_str(), &png.width, &png.height, &n, 3);
    if (!px) return png;
    png.rgb.assign(px, px + std::size_t(png.width) * png.height * 3);
    stbi_image_free(px);
    return png;
}

bool near(const Rgb& a, const Rgb& b, int tolerance) {
    return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance &&
           std::abs(a.b - b.b) <= tolerance;
}

std::size_t countNear(const Png& png, const Rgb& c, int tolerance, int x0 = 0, int y0 = 0,
                      int x1 = -1, int y1 = -1) {
    if (x1 < 0) x1 = png.width;
    if (y1 < 0) y1 = png.height;
    std::size_t n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) n += near(png.at(x, y), c, tolerance);
    return n;
}

bool dark(const Rgb& c) {
    return c.r < 60 && c.g < 60 && c.b < 60;
}
// Text is anti-aliased: its ink includes the grey edge pixels, but not the light grid lines.
bool inked(const Rgb& c) {
    return std::max({c.r, c.g, c.b}) < 160;
}

// The longest run of dark pixels in any row: the frame's bottom or top edge.
int longestDarkRow(const Png& png, int* rowOut = nullptr) {
    int best = 0;
    for (int y = 0; y < png.height; ++y) {
        int run = 0;
        for (int x = 0; x < png.width; ++x) {
            run = dark(png.at(x, y)) ? run + 1 : 0;
            if (run > best) {
                best = run;
                if (rowOut) *rowOut = y;
            }
        }
    }
    return best;
}

int longestDarkColumn(const Png& png) {
    int best = 0;
    for (int x = 0; x < png.width; ++x) {
        int run = 0;
        for (int y = 0; y < png.height; ++y) {
            run = dark(png.at(x, y)) ? run + 1 : 0;
            best = std::max(best, run);
        }
    }
    return best;
}

// Area of the union of two discs of radius r whose centres are d apart (d < 2r).
double twoDiscUnion(double r, double d) {
    const double lens = 2 * r * r * std::acos(d / (2 * r)) - 0.5 * d * std::sqrt(4 * r * r - d * d);
    return 2 * kPi * r * r - lens;
}

SphereViewSpec frontView(double u0, double u1, double v0, double v1, double pixel) {
    SphereViewSpec s;
    s.look = ViewAxis::PlusY;
    s.u0 = u0, s.u1 = u1, s.v0 = v0, s.v1 = v1;
    s.pixel = pixel;
    return s;
}

}  // namespace

// ---- ticks ------------------------------------------------------------------------------

TEST(ImagingTicks, NiceTicksAreRoundNumbers) {
    const std::vector<double> t = niceTicks(0.0, 0.43);
    ASSERT_EQ(t.size(), 5u);
    for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t[i], 0.1 * double(i), 1e-12);
    EXPECT_EQ(tickLabels(t), (std::vector<std::string>{"0.0", "0.1", "0.2", "0.3", "0.4"}));

    const std::vector<double> s = niceTicks(-1.0, 1.0, 5);
    EXPECT_EQ(s, (std::vector<double>{-1.0, -0.5, 0.0, 0.5, 1.0}));
    EXPECT_EQ(tickLabels(s)[0], "\u22121.0");  // a true minus sign

    EXPECT_EQ(niceTicks(3.0, 97.0, 6), (std::vector<double>{20, 40, 60, 80}));
    EXPECT_EQ(tickLabels({0, 25, 50}), (std::vector<std::string>{"0", "25", "50"}));
    EXPECT_TRUE(niceTicks(1.0, 1.0).empty());
    for (int maxTicks = 2; maxTicks < 12; ++maxTicks)
        EXPECT_LE(niceTicks(-0.0123, 7.89, maxTicks).size(), std::size_t(maxTicks));
}

TEST(ImagingTicks, LogTicksUseDecadesOrOneTwoFive) {
    const LogTicks d = logTicks(1e-3, 10.0);
    ASSERT_EQ(d.major.size(), 5u);
    EXPECT_NEAR(d.major.front(), 1e-3, 1e-15);
    EXPECT_NEAR(d.major.back(), 10.0, 1e-12);
    EXPECT_EQ(d.minor.size(), 4u * 8u);  // 2…9 in each of the four decades
    EXPECT_EQ(logTickLabels(d.major),
              (std::vector<std::string>{"0.001", "0.01", "0.1", "1", "10"}));

    // A sweep of shoe speeds spans less than a decade: 1-2-5 ticks, not one lonely 10⁻¹.
    const LogTicks v = logTicks(0.045, 0.44);
    ASSERT_EQ(v.major.size(), 3u);
    EXPECT_NEAR(v.major[0], 0.05, 1e-12);
    EXPECT_NEAR(v.major[1], 0.1, 1e-12);
    EXPECT_NEAR(v.major[2], 0.2, 1e-12);
    EXPECT_EQ(logTickLabels({1e-6, 2e5}), (std::vector<std::string>{"10⁻⁶", "2×10⁵"}));
    // One style per axis, not "1000" next to "10⁴".
    EXPECT_EQ(logTickLabels({100, 1000, 1e4}), (std::vector<std::string>{"10²", "10³", "10⁴"}));
}

// ---- silhouettes -------------------------------------------------------------------------

TEST(ImagingSilhouette, OneLayerOfSpheresGivesNPiRSquared) {
    // 7 × 4 spheres of radius r on a square lattice 2.3 r apart, at offsets that fall
    // anywhere within a pixel, seen along +y with 20 pixels per radius.
    const double r = 0.5e-3, pixel = r / 20;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-0.1 * r, 0.1 * r);
    SphereSet s;
    for (int i = 0; i < 7; ++i)
        for (int k = 0; k < 4; ++k) {
            s.centres.push_back(
                {2.3 * r * i + jitter(rng), jitter(rng), 2.3 * r * k + jitter(rng)});
            s.radii.push_back(r);
        }
    const SphereViewSpec view = frontView(-2 * r, 17 * r, -2 * r, 9 * r, pixel);
    const SilhouetteMask mask = renderSilhouette(view, s);
    const double exact = 28 * kPi * r * r;
    EXPECT_NEAR(projectedArea(mask) / exact, 1.0, 0.01);
    EXPECT_NEAR(projectedArea(mask) / exact, 1.0, 0.002) << "sub-samples make it sub-pixel";
    // The coloured rendering measures the same silhouette.
    EXPECT_EQ(renderSphereView(view, s).mask.bits, mask.bits);
    EXPECT_EQ(renderSphereView(view, s).drawn, 28u);

    // Coarser pixels still converge: at r / 5 the error stays under 1%.
    SphereViewSpec coarse = view;
    coarse.pixel = r / 5;
    EXPECT_NEAR(projectedArea(renderSilhouette(coarse, s)) / exact, 1.0, 0.01);
}

TEST(ImagingSilhouette, OverlappingSpheresGiveTheUnionArea) {
    const double r = 1.0, pixel = r / 20;
    // Two equal spheres overlapping by 0.8 r (and at different depths): the analytic lens.
    SphereSet two;
    two.centres = {{0.0, 0.0, 0.0}, {1.2 * r, 3.0, 0.1}};
    two.radii = {r, r};
    const SilhouetteMask m2 = renderSilhouette(frontView(-2, 3.5, -2, 2, pixel), two);
    EXPECT_NEAR(projectedArea(m2) / twoDiscUnion(r, std::hypot(1.2, 0.1)), 1.0, 0.003);

    // Three unequal spheres against fine Monte Carlo sampling of the union of their discs.
    SphereSet three;
    three.centres = {{0.0, 0.0, 0.0}, {0.9, -1.0, 0.4}, {0.3, 2.0, -0.8}};
    three.radii = {1.0, 0.7, 0.55};
    const SilhouetteMask m3 = renderSilhouette(frontView(-1.5, 2.0, -2.0, 1.5, pixel), three);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.5, 2.0), v(-2.0, 1.5);
    const int samples = 4'000'000;
    int inside = 0;
    for (int n = 0; n < samples; ++n) {
        const double x = u(rng), z = v(rng);
        for (std::size_t k = 0; k < 3; ++k)
            if (std::hypot(x - three.centres[k][0], z - three.centres[k][2]) < three.radii[k]) {
                ++inside;
                break;
            }
    }
    const double monteCarlo = 3.5 * 3.5 * inside / samples;  // ± 0.1% (1 σ)
    EXPECT_NEAR(projectedArea(m3) / monteCarlo, 1.0, 0.005);
    EXPECT_LT(projectedArea(m3), kPi * (1.0 + 0.49 + 0.3025) - 0.05)
        << "overlap not double counted";
}

TEST(ImagingSilhouette, AreaInsideAWindowAndOutsideTheView) {
    const double r = 1.0, pixel = r / 20;
    SphereSet s;
    s.centres = {{0.0, 0.0, 0.0}, {50.0, 0.0, 0.0}};  // the second is far outside the window
    s.radii = {r, r};
    const SilhouetteMask m = renderSilhouette(frontView(-2, 2, -2, 2, pixel), s);
    EXPECT_NEAR(projectedArea(m, -5, 0, -5, 5), 0.5 * kPi, 0.003 * kPi) << "left half";
    EXPECT_NEAR(projectedArea(m, -5, 5, 0, 5), 0.5 * kPi, 0.003 * kPi) << "top half";
    EXPECT_EQ(renderSphereView(frontView(-2, 2, -2, 2, pixel), s).drawn, 1u);

    // Depth limits keep only the spheres near the front wall.
    SphereSet deep;
    deep.centres = {{0.0, 0.1, 0.0}, {0.0, 5.0, 1.5}};
    deep.radii = {r, r};
    SphereViewSpec near = frontView(-2, 2, -2, 3, pixel);
    near.depthMax = 2.0;
    EXPECT_NEAR(projectedArea(renderSilhouette(near, deep)), kPi, 0.003 * kPi);
}

TEST(ImagingSilhouette, SurfaceProfileOfARowOfSpheres) {
    // Spheres resting on z = 0, touching, radius 1 mm: h(x) = r + √(r² − (x − x_k)²).
    const double r = 1e-3, pixel = r / 20;
    SphereSet s;
    for (int k = 0; k < 5; ++k) {
        s.centres.push_back({2 * r * k, 0.0, r});
        s.radii.push_back(r);
    }
    SphereViewSpec view = frontView(-2 * r, 12 * r, -r, 4 * r, pixel);
    const SurfaceProfile p = surfaceProfile(renderSilhouette(view, s));
    ASSERT_EQ(p.u.size(), 280u);
    // The profile is the top of the whole pixel column: the highest of the exact tops at the
    // column's four sub-sample centres, to within a sub-sample row (pixel / 4).
    auto exactTop = [&](double x) {
        double top = std::nan("");
        for (int k = 0; k < 5; ++k) {
            const double dx = x - 2 * r * k;
            if (std::abs(dx) < r)
                top = std::isnan(top) ? r + std::sqrt(r * r - dx * dx)
                                      : std::max(top, r + std::sqrt(r * r - dx * dx));
        }
        return top;
    };
    int checked = 0, empty = 0;
    for (std::size_t i = 0; i < p.u.size(); ++i) {
        double expected = std::nan("");
        for (int sx = 0; sx < SilhouetteMask::kSub; ++sx) {
            const double top =
                exactTop(p.u[i] - pixel / 2 + (sx + 0.5) * pixel / SilhouetteMask::kSub);
            if (!std::isnan(top)) expected = std::isnan(expected) ? top : std::max(expected, top);
        }
        if (std::isnan(expected)) {
            EXPECT_TRUE(std::isnan(p.h[i])) << "no sphere at x = " << p.u[i];
            ++empty;
            continue;
        }
        EXPECT_NEAR(p.h[i], expected, pixel / 4) << "x = " << p.u[i];
        ++checked;
    }
    EXPECT_GT(checked, 150);
    EXPECT_GT(empty, 50);
}

// ---- the coloured view ------------------------------------------------------------------

TEST(ImagingSphereView, NearerSphereWinsWhateverTheOrder) {
    const double pixel = 0.05;
    SphereViewSpec view = frontView(-3, 3, -3, 3, pixel);
    view.valueMin = 0;
    view.valueMax = 1;
    view.depthCue = 0;
    // The colour at (u, v) = (offset, 0): 0 is the centre of both spheres, 1.25 lies on the
    // far sphere's rim, outside the near one.
    auto colourAt = [&](const SphereSet& s, ViewAxis look, double offset) {
        SphereViewSpec v = view;
        v.look = look;
        const SphereView out = renderSphereView(v, s);
        return out.picture.at(static_cast<int>((offset - v.u0) / pixel), out.picture.height() / 2);
    };
    auto centreColour = [&](const SphereSet& s, ViewAxis look) { return colourAt(s, look, 0.0); };
    // Value 0 (purple) at y = 0, value 1 (yellow) at y = 2, same x and z; both orders.
    for (bool swap : {false, true}) {
        SphereSet s;
        s.centres = {{0.0, 0.0, 0.0}, {0.0, 2.0, 0.0}};
        s.radii = {1.0, 1.5};  // the far sphere is bigger, so its rim shows around the near one
        s.values = {0.0, 1.0};
        if (swap) {
            std::swap(s.centres[0], s.centres[1]);
            std::swap(s.radii[0], s.radii[1]);
            std::swap(s.values[0], s.values[1]);
        }
        const Rgb front = centreColour(s, ViewAxis::PlusY);
        const Rgb back = centreColour(s, ViewAxis::MinusY);
        // Shading scales the colour; its hue stays: purple has blue > green, yellow green > blue.
        EXPECT_GT(front.b, front.g) << "looking along +y the y = 0 sphere (purple) is in front";
        EXPECT_GT(back.g, back.b) << "looking along −y the y = 2 sphere (yellow) is in front";
        const Rgb rim = colourAt(s, ViewAxis::PlusY, 1.25);
        EXPECT_GT(rim.g, rim.b) << "the far, bigger sphere shows around the near one";
    }
}

TEST(ImagingSphereView, FigureHasSpheresOutlinesAxesAndColourBar) {
    const fs::path dir = freshDir("sphere_view");
    const double r = 0.5e-3;
    SphereSet s;
    for (int i = 0; i < 12; ++i)
        for (int k = 0; k < 6; ++k) {
            s.centres.push_back({2.05 * r * i + (k % 2) * r, 0.0, r + 1.8 * r * k});
            s.radii.push_back(r);
            s.values.push_back(0.05 * i);
        }
    SphereViewSpec v = frontView(-2e-3, 14e-3, -2e-3, 12e-3, 0.04e-3);
    v.valueMax = 0.6;
    v.valueLabel = "speed (m/s)";
    v.title = "front view";
    v.uLabel = "x (mm)";
    v.vLabel = "z (mm)";
    v.labelScale = 1e3;
    v.outlines.push_back(rectangleOutline(-1e-3, 0, 13e-3, 11e-3, Rgb{220, 30, 30}, 3.0));
    const SilhouetteMask mask = writeSphereViewPng(v, s, dir / "front.png");
    EXPECT_NEAR(projectedArea(mask) / (72 * kPi * r * r), 1.0, 0.01);

    const Png png = readPng(dir / "front.png");
    ASSERT_GT(png.width, 400 + 100) << "400 px of picture plus axes and colour bar";
    EXPECT_GT(png.height, 350);
    EXPECT_GT(longestDarkRow(png), 390) << "the frame's edge";
    EXPECT_GT(longestDarkColumn(png), 340);
    EXPECT_GT(countNear(png, Rgb{220, 30, 30}, 10), 1000u) << "the outline";
    // The colour bar shows both ends of the map unshaded; the spheres are shaded versions.
    const ColourMap map = ColourMap::viridis();
    EXPECT_GT(countNear(png, map.at(0.0), 3), 30u);
    EXPECT_GT(countNear(png, map.at(1.0), 3), 30u);
    std::size_t coloured = 0;
    for (int y = 0; y < png.height; ++y)
        for (int x = 0; x < png.width; ++x) {
            const Rgb c = png.at(x, y);
            coloured += std::max({c.r, c.g, c.b}) - std::min({c.r, c.g, c.b}) > 40;
        }
    EXPECT_GT(coloured, std::size_t(0.5 * projectedArea(mask) / (0.04e-3 * 0.04e-3)));
}

// ---- plots and maps ---------------------------------------------------------------------

TEST(ImagingPlot, LinesMarkersLegendAndAxes) {
    const fs::path dir = freshDir("plot");
    PlotSeries data{"simulation", {0.05, 0.1, 0.2, 0.4}, {1.0, 0.83, 0.52, 0.31}};
    data.line = false;
    data.markers = true;
    data.markerRadius = 6;
    PlotSeries fit{"fit", {}, {}};
    for (double v = 0.04; v <= 0.45; v += 0.005) {
        fit.x.push_back(v);
        fit.y.push_back(std::min(1.0, std::pow(0.07 / v, 0.9)));
    }
    fit.dashed = true;
    PlotSpec spec;
    spec.title = "δ(v)";
    spec.xLabel = "shoe speed v (m/s)";
    spec.yLabel = "fill ratio δ";
    for (bool log : {false, true}) {
        spec.logX = spec.logY = log;
        const fs::path file = dir / (log ? "log.png" : "linear.png");
        writePlotPng(spec, {data, fit}, file);
        const Png png = readPng(file);
        ASSERT_EQ(png.width, 900);
        ASSERT_EQ(png.height, 600);
        // The frame: its top and bottom edges are the two long dark rows, its left edge the
        // long dark column; tick labels and the y label are left of it, the x label below.
        std::vector<int> frameRows;
        for (int y = 0; y < png.height; ++y) {
            int run = 0, best = 0;
            for (int x = 0; x < png.width; ++x)
                best = std::max(best, run = dark(png.at(x, y)) ? run + 1 : 0);
            if (best > 600) frameRows.push_back(y);
        }
        ASSERT_FALSE(frameRows.empty());
        EXPECT_LT(frameRows.front(), 100) << "top edge under the title";
        EXPECT_GT(frameRows.back(), 450) << "bottom edge above the x labels";
        EXPECT_GT(longestDarkColumn(png), 400) << "y axis";
        int frameLeft = 0;
        for (int x = 0; x < png.width / 2 && !frameLeft; ++x) {
            int run = 0;
            for (int y = 0; y < png.height; ++y)
                if ((run = dark(png.at(x, y)) ? run + 1 : 0) > 400) frameLeft = x;
        }
        ASSERT_GT(frameLeft, 30) << "room for the y tick labels and label";
        std::size_t leftInk = 0, belowInk = 0;
        for (int y = 0; y < png.height; ++y)
            for (int x = 0; x < frameLeft - 2; ++x) leftInk += inked(png.at(x, y));
        for (int y = frameRows.back() + 2; y < png.height; ++y)
            for (int x = 0; x < png.width; ++x) belowInk += inked(png.at(x, y));
        EXPECT_GT(leftInk, 200u);
        EXPECT_GT(belowInk, 400u);
        EXPECT_GT(countNear(png, seriesColour(0), 0), 4 * 60u) << "four markers";
        EXPECT_GT(countNear(png, seriesColour(1), 0), 300u) << "the dashed fit";
    }
}

TEST(ImagingPlot, EmptyAndDegenerateDataStillDraw) {
    const fs::path dir = freshDir("plot_degenerate");
    PlotSpec spec;
    spec.logY = true;
    writePlotPng(spec,
                 {PlotSeries{"constant", {1, 2, 3}, {0.5, 0.5, 0.5}},
                  PlotSeries{"negative", {1, 2}, {-1, 0}}},
                 dir / "p.png");
    writePlotPng(PlotSpec{}, {}, dir / "empty.png");
    EXPECT_EQ(readPng(dir / "p.png").width, 900);
    EXPECT_EQ(readPng(dir / "empty.png").height, 600);
}

TEST(ImagingFieldMap, ColoursNoDataArrowsAndBar) {
    const fs::path dir = freshDir("field_map");
    ScalarField2D f;
    f.nu = 40;
    f.nv = 20;
    f.u0 = -20e-3, f.u1 = 20e-3, f.v0 = -10e-3, f.v1 = 10e-3;
    for (int j = 0; j < f.nv; ++j)
        for (int i = 0; i < f.nu; ++i)
            f.values.push_back(i < 4 && j < 4 ? std::nan("") : 0.1 + 0.5 * i / (f.nu - 1));
    std::vector<Arrow> arrows;
    for (int j = 1; j < f.nv; j += 3)
        for (int i = 1; i < f.nu; i += 3)
            arrows.push_back({-20e-3 + (i + 0.5) * 1e-3, -10e-3 + (j + 0.5) * 1e-3, 0.1, -0.05});
    FieldMapSpec spec;
    spec.title = "packing fraction";
    spec.uLabel = "x (mm)";
    spec.vLabel = "z (mm)";
    spec.labelScale = 1e3;
    spec.valueLabel = "packing fraction";
    spec.valueMin = 0.0;
    spec.valueMax = 0.7;
    spec.arrowUnit = "m/s";
    writeFieldMapPng(spec, f, arrows, dir / "map.png");
    writeFieldMapPng(spec, f, {}, dir / "plain.png");

    const Png png = readPng(dir / "map.png"), plain = readPng(dir / "plain.png");
    ASSERT_GT(png.width, 720);
    EXPECT_GT(longestDarkRow(png), 700) << "the map's frame, 720 px wide";
    // Four by four cells without data, each 18 px square.
    EXPECT_GT(countNear(png, kNoDataColour, 0), std::size_t(0.8 * 72 * 72));
    // Data from 0.1 to 0.6 on a bar from 0 to 0.7: the bar's end colours are nowhere else.
    const ColourMap viridis = ColourMap::viridis();
    EXPECT_GT(countNear(png, viridis.at(0.6 / 0.7), 2), 18u * 300) << "the last column";
    EXPECT_GT(countNear(png, viridis.at(0.0), 2), 15u) << "colour bar bottom";
    EXPECT_GT(countNear(png, viridis.at(1.0), 2), 15u) << "colour bar top";
    EXPECT_EQ(countNear(png, viridis.at(1.0), 2, 0, 0, 700), 0u) << "not in the map";
    EXPECT_GT(countNear(png, kWhite, 0), countNear(plain, kWhite, 0) + 2000) << "white arrows";
    EXPECT_GT(png.height, plain.height) << "a line of notes for the arrow key";
}

// ---- canvas, text, files ------------------------------------------------------------------

TEST(ImagingCanvas, DiscCoverageAndClip) {
    Canvas c(100, 100, kWhite);
    c.disc(50.3, 49.6, 20.0, kBlack);
    double ink = 0;
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 100; ++x) ink += 1.0 - c.at(x, y).r / 255.0;
    EXPECT_NEAR(ink, kPi * 400, 0.01 * kPi * 400);
    c.setClip(0, 0, 10, 10);
    c.fillRect(0, 0, 100, 100, Rgb{255, 0, 0});
    EXPECT_EQ(c.at(5, 5), (Rgb{255, 0, 0}));
    EXPECT_EQ(c.at(50, 50), kBlack);
}

TEST(ImagingText, FontDrawsUprightAndRotated) {
    const Font& font = Font::regular();
    ASSERT_TRUE(font.available()) << "fonts-dejavu-core is a dependency (scripts/install-deps)";
    EXPECT_NEAR(font.width("0.25", 28), 2 * font.width("0.25", 14), 2.0);
    auto inkBox = [](const Canvas& c) {
        int x0 = c.width(), y0 = c.height(), x1 = -1, y1 = -1;
        for (int y = 0; y < c.height(); ++y)
            for (int x = 0; x < c.width(); ++x)
                if (c.at(x, y).r < 128)
                    x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x),
                    y1 = std::max(y1, y);
        return std::array<int, 4>{x0, y0, x1, y1};
    };
    TextStyle s;
    s.size = 16;
    s.h = HAlign::Centre;
    Canvas upright(300, 300);
    font.draw(upright, 150, 150, "height h (mm)", s);
    const auto a = inkBox(upright);
    EXPECT_GT(a[2] - a[0], 3 * (a[3] - a[1]));
    EXPECT_NEAR(0.5 * (a[0] + a[2]), 150, 2) << "centred";
    EXPECT_LE(a[3], 150 + 5) << "baseline at y = 150 (descenders below)";
    s.vertical = true;
    Canvas rotated(300, 300);
    font.draw(rotated, 150, 150, "height h (mm)", s);
    const auto b = inkBox(rotated);
    EXPECT_GT(b[3] - b[1], 3 * (b[2] - b[0]));
    EXPECT_NEAR(0.5 * (b[1] + b[3]), 150, 2) << "centred";
}

TEST(ImagingPng, AtomicWriteLeavesNoTemporaryFile) {
    const fs::path dir = freshDir("atomic");
    Canvas c(20, 10, Rgb{10, 200, 30});
    writePng(c, dir / "a.png");
    writePng(Canvas(20, 10, Rgb{200, 10, 30}), dir / "a.png");  // replaces
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    EXPECT_EQ(names, std::vector<std::string>{"a.png"});
    const Png png = readPng(dir / "a.png");
    ASSERT_EQ(png.width, 20);
    EXPECT_EQ(png.at(3, 3), (Rgb{200, 10, 30}));
    EXPECT_THROW(writePng(c, dir / "missing" / "b.png"), UsageError);
    EXPECT_FALSE(fs::exists(dir / "missing"));
}

// stbi_write_png ignores fwrite's errors: on a full disk (/dev/full under the temporary's
// name) it would report success for a cut picture. The picture is written by AtomicFile, so
// the failure is a FileError and the previous picture stays.
TEST(ImagingPng, AFullDiskIsAnErrorAndKeepsThePreviousPicture) {
    const fs::path dir = freshDir("full_disk");
    writePng(Canvas(20, 10, Rgb{10, 200, 30}), dir / "a.png");
    {
        AtomicFile out(dir / "a.png");
        fs::remove(out.tempPath());
        fs::create_symlink("/dev/full", out.tempPath());
        EXPECT_THROW(writePng(Canvas(20, 10, Rgb{200, 10, 30}), out), FileError);
        EXPECT_THROW(out.commit(), FileError);
    }
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    EXPECT_EQ(names, std::vector<std::string>{"a.png"});
    EXPECT_EQ(readPng(dir / "a.png").at(3, 3), (Rgb{10, 200, 30}));
}
