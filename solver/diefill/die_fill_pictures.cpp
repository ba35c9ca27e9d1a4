#include "solver/diefill/die_fill_pictures.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "imaging/field_map.h"
#include "imaging/plot.h"
#include "imaging/sphere_view.h"
#include "solver/diefill/sweep_job.h"

namespace sdfdem {

namespace {

/// The particles of `sim` as spheres (optionally only those `select` keeps), coloured by speed.
template <typename Select>
SphereSet spheresOf(const Simulation& sim, Select select) {
    SphereSet s;
    const Particles& p = sim.particles();
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (!select(p.position[k])) continue;
        s.centres.push_back({p.position[k].x(), p.position[k].y(), p.position[k].z()});
        s.radii.push_back(p.radius[k]);
        s.values.push_back(p.velocity[k].norm());
    }
    return s;
}

ScalarField2D toScalarField(const Field2& f) {
    ScalarField2D s;
    s.nu = f.nu;
    s.nv = f.nv;
    s.u0 = f.u0;
    s.u1 = f.u0 + f.nu * f.du;
    s.v0 = f.v0;
    s.v1 = f.v0 + f.nv * f.dv;
    s.values = f.value;
    return s;
}

}  // namespace

double frontProjectedArea(const DieFill& fill, const Simulation& sim, Field2* profile) {
    const DieFillSpec& spec = fill.spec();
    const WallKinematics shoe = sim.wallKinematics(fill.shoeWall());
    const SphereSet spheres = spheresOf(sim, [&](const Vec3& x) { return fill.inShoe(x, shoe); });
    const double d = meanDiameter(sim.particles());
    SphereViewSpec view;
    view.look = ViewAxis::PlusY;
    const double x0 = shoe.pose.translation.x();
    view.u0 = x0 + spec.shoeInnerMin[0];
    view.u1 = x0 + spec.shoeInnerMax[0];
    view.v0 = fill.tableTop();
    view.v1 = fill.tableTop() + (spec.shoeInnerMax[2] - spec.shoeInnerMin[2]);
    view.pixel = std::max(d, 1e-4) / 10.0;
    const SilhouetteMask mask = renderSilhouette(view, spheres);
    if (profile) {
        const SurfaceProfile h = surfaceProfile(mask);
        profile->nu = static_cast<int>(h.u.size());
        profile->nv = 1;
        profile->u0 = spec.shoeInnerMin[0];  // in the shoe's frame
        profile->du = view.pixel;
        profile->v0 = 0.0;
        profile->dv = 0.0;
        profile->value.resize(h.h.size());
        for (std::size_t i = 0; i < h.h.size(); ++i)
            profile->value[i] = std::isfinite(h.h[i]) ? h.h[i] - fill.tableTop() : h.h[i];
    }
    return projectedArea(mask);
}

void writeFrontView(const DieFill& fill, const Simulation& sim, const std::string& title,
                    const std::filesystem::path& path) {
    const DieFillSpec& spec = fill.spec();
    const WallKinematics shoe = sim.wallKinematics(fill.shoeWall());
    const double x0 = shoe.pose.translation.x();
    const double height = spec.shoeInnerMax[2] - spec.shoeInnerMin[2];
    SphereViewSpec view;
    view.look = ViewAxis::PlusY;
    const double strokeStart = fill.state().strokeStart >= 0.0
                                   ? x0 - (sim.time() - fill.state().strokeStart) * spec.shoeSpeed
                                   : x0;
    const double startX = std::min(strokeStart, x0);
    view.u0 = std::min(startX + spec.shoeInnerMin[0], spec.cavityMin[0]) - 0.005;
    view.u1 = std::max(startX + spec.stroke + spec.shoeInnerMax[0], spec.cavityMax[0]) + 0.005;
    view.v0 = spec.cavityMin[2] - 0.002;
    view.v1 = fill.tableTop() + height + 0.002;
    view.pixel = std::max((view.u1 - view.u0) / 1400.0, 0.05e-3);
    view.valueMin = 0.0;
    view.valueMax = std::max(0.2, 3.0 * spec.shoeSpeed);
    view.valueLabel = "speed (m/s)";
    view.title = title;
    view.uLabel = "x (mm)";
    view.vLabel = "z (mm)";
    view.labelScale = 1e3;
    const double top = fill.tableTop();
    view.outlines.push_back(rectangleOutline(x0 + spec.shoeInnerMin[0], top,
                                             x0 + spec.shoeInnerMax[0], top + height,
                                             Rgb{200, 30, 30}, 2.0));
    ViewOutline table;
    table.points = {{view.u0, top},
                    {spec.cavityMin[0], top},
                    {spec.cavityMin[0], spec.cavityMin[2]},
                    {spec.cavityMax[0], spec.cavityMin[2]},
                    {spec.cavityMax[0], top},
                    {view.u1, top}};
    table.colour = kBlack;
    view.outlines.push_back(table);
    const MassBalance b = fill.massBalance(sim);
    view.notes.push_back(fmt::format(
        "phase {}, shoe at x = {:.1f} mm, {} particles in the die, fill ratio {:.3f}; red: the "
        "shoe's interior, black: table top and cavity box",
        phaseName(fill.phase()), x0 * 1e3, b.inDie, fill.fillRatio(sim)));
    writeSphereViewPng(view, spheresOf(sim, [](const Vec3&) { return true; }), path);
}

void writeDieFillPlots(const DieFillRecord& record, const DieFill& fill, const std::string& name,
                       const std::filesystem::path& dir) {
    // A restart into another folder that ends where its checkpoint did has no sample: no plot.
    if (record.samples().empty()) return;
    std::vector<double> t, delta, area;
    for (const DieFillSample& s : record.samples()) {
        t.push_back(s.time);
        delta.push_back(s.fillRatio);
        area.push_back(s.projectedArea * 1e6);
    }
    const DieFillState& st = fill.state();
    auto marker = [&](double time, double y0, double y1, const std::string& label) {
        PlotSeries s(label, {time, time}, {y0, y1});
        s.dashed = true;
        s.lineWidth = 1.5;
        return s;
    };
    PlotSpec p;
    p.title = fmt::format("{}: fill ratio, shoe at {:.3g} m/s", name, fill.spec().shoeSpeed);
    p.xLabel = "time t (s)";
    p.yLabel = "fill ratio δ = die mass / (cavity volume × bulk density)";
    p.yMin = 0.0;
    std::vector<PlotSeries> series = {PlotSeries("δ(t)", t, delta)};
    const double yMax = std::max(1.05, *std::max_element(delta.begin(), delta.end()) + 0.05);
    p.yMax = yMax;
    if (st.strokeStart >= 0.0) {
        series.push_back(marker(st.strokeStart, 0.0, yMax, "stroke starts"));
        series.push_back(marker(st.strokeStart + fill.spec().stroke / fill.spec().shoeSpeed, 0.0,
                                yMax, "stroke ends"));
    }
    writePlotPng(p, series, dir / "fill_ratio.png");

    PlotSpec q;
    q.title = fmt::format("{}: frontal projected area of the powder in the shoe", name);
    q.xLabel = "time t (s)";
    q.yLabel = "projected area (mm²)";
    q.yMin = 0.0;
    writePlotPng(q, {PlotSeries("silhouette through the front wall", t, area)},
                 dir / "projected_area.png");
}

void writeFillMapPictures(const FillMaps& maps, const std::string& name,
                          const std::filesystem::path& dir) {
    FieldMapSpec top;
    top.title = fmt::format("{}: packing fraction in the die, seen from the top", name);
    top.uLabel = "x (mm)";
    top.vLabel = "y (mm)";
    top.labelScale = 1e3;
    top.valueLabel = "packing fraction (solid / free volume of each column)";
    top.valueMin = 0.0;
    top.valueMax = 0.7;
    writeFieldMapPng(top, toScalarField(maps.top), {}, dir / "fill_map_top.png");
    FieldMapSpec cut = top;
    cut.title = fmt::format("{}: packing fraction in the die, cut through y = 0", name);
    cut.vLabel = "z (mm)";
    cut.valueLabel = "packing fraction (in a slab two diameters thick)";
    writeFieldMapPng(cut, toScalarField(maps.cut), {}, dir / "fill_map_cut.png");
    FieldMapSpec load = top;
    load.title = fmt::format("{}: load on the die's floor at the end", name);
    load.valueLabel = "pressure on the floor (Pa)";
    double highest = 0.0;
    for (double p : maps.floorLoad.value) highest = std::max(highest, p);
    load.valueMax = highest > 0.0 ? highest : 1.0;  // an empty floor: a map of zeros
    writeFieldMapPng(load, toScalarField(maps.floorLoad), {}, dir / "floor_load.png");
}

void writeVelocityFieldPicture(const VelocityField& field, const std::string& title,
                               const std::filesystem::path& path) {
    ScalarField2D speed = toScalarField(field.u);
    std::vector<Arrow> arrows;
    for (int row = 0; row < field.u.nv; ++row)
        for (int col = 0; col < field.u.nu; ++col) {
            const std::size_t k = static_cast<std::size_t>(row) * field.u.nu + col;
            const double u = field.u.value[k], w = field.w.value[k];
            if (!(std::isfinite(u) && std::isfinite(w))) {
                speed.values[k] = std::nan("");
                continue;
            }
            speed.values[k] = std::hypot(u, w);
            arrows.push_back({field.u.u0 + (col + 0.5) * field.u.du,
                              field.u.v0 + (row + 0.5) * field.u.dv, u, w});
        }
    FieldMapSpec spec;
    spec.title = title;
    spec.uLabel = "x in the shoe's frame (mm)";
    spec.vLabel = "z (mm)";
    spec.labelScale = 1e3;
    spec.valueLabel = "speed relative to the shoe (m/s)";
    spec.valueMin = 0.0;
    spec.maxWidth = 900;
    spec.arrowUnit = "m/s";
    spec.notes = {
        "particles within two diameters of the shoe's front wall, mean velocity per "
        "bin of one diameter; the shoe moves along +x, the die is below z = 0"};
    writeFieldMapPng(spec, speed, arrows, path);
}

void writeSweepPlot(const SweepResult& sweep, const std::string& name,
                    const std::filesystem::path& path) {
    std::vector<double> v, d;
    for (const SweepPoint& p : sweep.points)
        if (p.ok) {
            v.push_back(p.speed);
            d.push_back(p.fillRatio);
        }
    PlotSpec spec;
    spec.title = fmt::format("{}: fill ratio against shoe speed", name);
    spec.xLabel = "shoe speed v (m/s)";
    spec.yLabel = "fill ratio δ";
    spec.logX = true;
    spec.logY = true;
    PlotSeries data("simulations", v, d);
    data.line = false;
    data.markers = true;
    std::vector<PlotSeries> series = {data};
    if (sweep.fit && sweep.fit->ok() && !v.empty()) {
        const auto [lv, ld] = sampleCriticalVelocityLaw(
            sweep.fit->vc, sweep.fit->n, std::min(v.front(), sweep.fit->vc) * 0.8, v.back() * 1.2);
        PlotSeries law(
            fmt::format("δ = (v_c/v)^n, v_c = {:.3g} ± {:.2g} m/s, n = {:.3g} ± {:.2g}",
                        sweep.fit->vc, sweep.fit->vcStdError, sweep.fit->n, sweep.fit->nStdError),
            lv, ld);
        law.dashed = true;
        series.push_back(law);
    }
    writePlotPng(spec, series, path);
}

}  // namespace sdfdem
