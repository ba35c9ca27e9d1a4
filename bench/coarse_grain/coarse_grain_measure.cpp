// coarse_grain_measure: the measurements of bench/coarse_grain/run, which checks that coarse
// graining does not change the answer (docs/coarse_grain.md, "Validation"). It reads the runs'
// own outputs (series.csv, summary.json, the snapshots) and prints one JSON object per run;
// `plot` draws the die fills' δ(t) of several runs on one picture.
//
//   coarse_grain_measure diefill RUN --die-radius 0.008 --depth 0.006 --density 2500
//       δ at the end and the packing fraction of the die's powder in layers from the top and
//       in rings from the axis
//   coarse_grain_measure discharge RUN --density 2500 --silo-radius 0.036 --from 0.05 --to 0.25
//       the silo's discharge rate W (kg/s) between two fractions of its powder gone, and the
//       settled bed's bulk density in a core of the silo
//   coarse_grain_measure heap RUN --pedestal-radius 0.06 [--time T]
//       the angle of repose of the heap on a fixed base (at its last snapshot, or at T)
//   coarse_grain_measure plot OUT.png --title T LABEL=RUN...
//       the fill ratio against time from the start of the stroke, one line per run
//   coarse_grain_measure plot-tsv OUT.png DATA.tsv --title T --x-label X --y-label Y
//       any x–y data: rows of "series <tab> points|line|fit <tab> x <tab> y", a series per label
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "imaging/colormap.h"
#include "imaging/plot.h"
#include "solver/output/hdf5_file.h"

namespace fs = std::filesystem;
using sdfdem::InputError;
constexpr double kPi = 3.14159265358979323846;

namespace {

/// series.csv as columns of text, by header name.
std::map<std::string, std::vector<std::string>> readSeries(const fs::path& run) {
    std::ifstream in(run / "series.csv");
    if (!in) throw InputError(fmt::format("{}: cannot read series.csv", run.string()));
    std::string line;
    std::getline(in, line);
    std::vector<std::string> names;
    std::stringstream header(line);
    for (std::string name; std::getline(header, name, ',');) names.push_back(name);
    std::map<std::string, std::vector<std::string>> columns;
    while (std::getline(in, line)) {
        std::stringstream row(line);
        std::string cell;
        for (std::size_t c = 0; c < names.size() && std::getline(row, cell, ','); ++c)
            columns[names[c]].push_back(cell);
    }
    return columns;
}

nlohmann::json readSummary(const fs::path& run) {
    std::ifstream in(run / "summary.json");
    if (!in) throw InputError(fmt::format("{}: cannot read summary.json", run.string()));
    return nlohmann::json::parse(in);
}

struct Snapshot {
    double time = 0;
    std::vector<double> position, radius;  // N × 3, N
    std::vector<std::uint64_t> id;
    std::size_t size() const { return radius.size(); }
};

Snapshot readSnapshot(const fs::path& file) {
    const sdfdem::Hdf5File f = sdfdem::Hdf5File::openReadOnly(file);
    Snapshot s;
    s.time = f.readAttributeDouble("/", "time");
    s.position = f.readDoubles("/position");
    s.radius = f.readDoubles("/radius");
    s.id = f.readUInt64s("/id");
    return s;
}

/// The run's snapshot files, in time order.
std::vector<fs::path> snapshotFiles(const fs::path& run) {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(run / "snapshots"))
        if (e.path().extension() == ".h5") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw InputError(fmt::format("{}: no snapshots", run.string()));
    return files;
}

double meanDiameter(const Snapshot& s) {
    double sum = 0;
    for (double r : s.radius) sum += 2 * r;
    return sum / s.size();
}

double sphereVolume(double r) {
    return 4.0 / 3.0 * kPi * r * r * r;
}

// --- die fill ------------------------------------------------------------------------------

/// The sample points of a sphere of radius 1: the centres of a 12³ grid over its bounding cube
/// that lie inside it (912 of them, each standing for (2/12)³; together 0.8% more than the
/// sphere's volume, the same for every sphere and λ).
std::vector<std::array<double, 3>> unitSphereSamples() {
    constexpr int n = 12;
    std::vector<std::array<double, 3>> points;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            for (int c = 0; c < n; ++c) {
                const std::array<double, 3> p = {-1 + (a + 0.5) * 2.0 / n, -1 + (b + 0.5) * 2.0 / n,
                                                 -1 + (c + 0.5) * 2.0 / n};
                if (p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= 1) points.push_back(p);
            }
    return points;
}

/// The packing fraction φ(r) of the die's powder in rings of width `ring` from the axis of a
/// cylindrical die (radius R, depth H), over its whole depth: each sphere's volume is split
/// among the rings by sample points (unitSphereSamples), so that a ring gets the part of a
/// sphere that lies in it (a wall layer thinner than a parcel is resolved).
std::vector<double> radialPackingFraction(const Snapshot& s, double radius, double depth,
                                          double ring) {
    static const std::vector<std::array<double, 3>> unit = unitSphereSamples();
    const int rings = static_cast<int>(std::ceil(radius / ring));
    std::vector<double> solid(rings, 0.0);
    for (std::size_t i = 0; i < s.size(); ++i) {
        const double r = s.radius[i], cx = s.position[3 * i], cy = s.position[3 * i + 1];
        const double cz = s.position[3 * i + 2];
        if (cz > 0 || cz < -depth) continue;
        const double sample = std::pow(2 * r / 12, 3);
        for (const auto& u : unit) {
            const double rho = std::hypot(cx + r * u[0], cy + r * u[1]), z = cz + r * u[2];
            if (rho < radius && z < 0 && z > -depth) solid[static_cast<int>(rho / ring)] += sample;
        }
    }
    for (int k = 0; k < rings; ++k) {
        const double r0 = k * ring, r1 = std::min(radius, (k + 1) * ring);
        solid[k] /= kPi * (r1 * r1 - r0 * r0) * depth;
    }
    return solid;
}

/// δ at the end, the packing fraction φ(z) of the die's powder in `layers` layers of a
/// cylindrical die of radius R and depth H (solid volume of the spheres whose centres lie in a
/// layer over the layer's volume π R² H / layers), and φ(r) in rings of width `ring`.
nlohmann::json measureDieFill(const fs::path& run, double radius, double depth, int layers,
                              double ring) {
    const nlohmann::json summary = readSummary(run);
    const Snapshot last = readSnapshot(snapshotFiles(run).back());
    std::vector<double> solid(layers, 0.0);
    for (std::size_t i = 0; i < last.size(); ++i) {
        const double x = last.position[3 * i], y = last.position[3 * i + 1];
        const double z = last.position[3 * i + 2];
        if (z >= 0 || z < -depth || x * x + y * y > radius * radius) continue;
        const int layer = std::min(layers - 1, static_cast<int>(-z / depth * layers));
        solid[layer] += sphereVolume(last.radius[i]);
    }
    const double layerVolume = kPi * radius * radius * depth / layers;
    nlohmann::json phi = nlohmann::json::array();
    for (double v : solid) phi.push_back(v / layerVolume);
    const nlohmann::json& fill = summary.at("die_fill");
    return {{"run", run.string()},
            {"fill_ratio", fill.at("fill_ratio")},
            {"bulk_density", fill.at("bulk_density")},
            {"layer_packing_fraction", phi},
            {"ring_width", ring},
            {"radial_packing_fraction", radialPackingFraction(last, radius, depth, ring)},
            {"time", last.time}};
}

// --- silo discharge ------------------------------------------------------------------------

/// Bulk density of the settled bed: the solid volume of the spheres whose centres lie in a core
/// cylinder (radius 2/3 of the silo's, from 1/6 to 2/3 of the bed's height) over its volume, in
/// the last snapshot before the gate opens.
double coreBulkDensity(const Snapshot& s, double siloRadius, double density) {
    double top = 0;
    for (std::size_t i = 0; i < s.size(); ++i) top = std::max(top, s.position[3 * i + 2]);
    const double rCore = 2.0 / 3.0 * siloRadius, z0 = top / 6.0, z1 = top * 2.0 / 3.0;
    double solid = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const double x = s.position[3 * i], y = s.position[3 * i + 1], z = s.position[3 * i + 2];
        if (z >= z0 && z < z1 && x * x + y * y < rCore * rCore) solid += sphereVolume(s.radius[i]);
    }
    return density * solid / (kPi * rCore * rCore * (z1 - z0));
}

/// W = the mass that left the domain between the moments `from` and `to` of the bed's mass
/// had gone, over the time it took (the parcels' masses from the first snapshot).
nlohmann::json measureDischarge(const fs::path& run, double density, double siloRadius, double from,
                                double to, double gateTime) {
    const std::vector<fs::path> files = snapshotFiles(run);
    const Snapshot first = readSnapshot(files.front());
    std::map<std::uint64_t, double> mass;
    double total = 0;
    for (std::size_t i = 0; i < first.size(); ++i) {
        mass[first.id[i]] = density * sphereVolume(first.radius[i]);
        total += mass[first.id[i]];
    }
    Snapshot settled = first;
    for (auto f = files.begin() + 1; f != files.end(); ++f) {
        Snapshot s = readSnapshot(*f);
        if (s.time > gateTime) break;
        settled = std::move(s);
    }
    std::vector<std::pair<double, double>> lost;  // (time, mass)
    // The summary in a local: a range-for over a member of a temporary reads freed memory.
    const nlohmann::json summary = readSummary(run);
    for (const auto& l : summary.at("final").at("lost_particles"))
        lost.emplace_back(l.at("time").get<double>(), mass.at(l.at("id").get<std::uint64_t>()));
    std::sort(lost.begin(), lost.end());
    double gone = 0, t0 = NAN, t1 = NAN, m0 = 0, m1 = 0;
    for (const auto& [t, m] : lost) {
        gone += m;
        if (std::isnan(t0) && gone >= from * total) t0 = t, m0 = gone;
        if (std::isnan(t1) && gone >= to * total) t1 = t, m1 = gone;
    }
    if (std::isnan(t1))
        throw InputError(
            fmt::format("{}: only {:.1f}% of the powder left the silo, fewer than the "
                        "{:.0f}% to measure to; run it longer",
                        run.string(), 100 * gone / total, 100 * to));
    return {{"run", run.string()},
            {"rate_kg_per_s", (m1 - m0) / (t1 - t0)},
            {"window_s", {t0, t1}},
            {"bed_mass_kg", total},
            {"bulk_density", coreBulkDensity(settled, siloRadius, density)},
            {"parcels", first.size()},
            {"mean_parcel_diameter", meanDiameter(first)}};
}

// --- heap ----------------------------------------------------------------------------------

/// The run's last snapshot at or before `time` (its last one if `time` is NaN).
Snapshot snapshotAt(const fs::path& run, double time) {
    const std::vector<fs::path> files = snapshotFiles(run);
    if (std::isnan(time)) return readSnapshot(files.back());
    std::optional<Snapshot> found;
    for (const fs::path& f : files) {
        Snapshot s = readSnapshot(f);
        if (s.time > time * (1 + 1e-9)) break;
        found = std::move(s);
    }
    if (!found)
        throw InputError(fmt::format("{}: no snapshot at or before t = {} s", run.string(), time));
    return *found;
}

/// The angle of repose of a heap on a pedestal of radius R: the heap's surface height in 16
/// sectors × annuli of two mean diameters (the highest sphere top in each), averaged over the
/// sectors, and a least-squares line through it from 0.3 R to 0.85 R; at `time` (the last
/// snapshot if NaN).
nlohmann::json measureHeap(const fs::path& run, double pedestalRadius, double time) {
    const Snapshot last = snapshotAt(run, time);
    const int sectors = 16, rings = static_cast<int>(pedestalRadius / (2 * meanDiameter(last)));
    std::vector<double> top(sectors * rings, 0.0);
    for (std::size_t i = 0; i < last.size(); ++i) {
        const double x = last.position[3 * i], y = last.position[3 * i + 1];
        const double z = last.position[3 * i + 2] + last.radius[i], r = std::hypot(x, y);
        if (z < 0 || r >= pedestalRadius) continue;
        const int ring = std::min(rings - 1, static_cast<int>(r / pedestalRadius * rings));
        const double a = std::atan2(y, x) + kPi;
        const int sector = std::min(sectors - 1, static_cast<int>(a / (2 * kPi) * sectors));
        top[ring * sectors + sector] = std::max(top[ring * sectors + sector], z);
    }
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    nlohmann::json profile = nlohmann::json::array();
    for (int ring = 0; ring < rings; ++ring) {
        double h = 0;
        for (int s = 0; s < sectors; ++s) h += top[ring * sectors + s] / sectors;
        const double r = (ring + 0.5) / rings * pedestalRadius;
        profile.push_back({r, h});
        if (r < 0.3 * pedestalRadius || r > 0.85 * pedestalRadius) continue;
        sx += r, sy += h, sxx += r * r, sxy += r * h, ++n;
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    return {{"run", run.string()},
            {"angle_deg", std::atan(-slope) * 180.0 / kPi},
            {"profile_m", profile},
            {"parcels_on_pedestal", last.size()},
            {"time", last.time}};
}

// --- plot ----------------------------------------------------------------------------------

/// δ(t − t_stroke) of each LABEL=RUN, one line each.
void plotFillRatios(const fs::path& out, const std::string& title,
                    const std::vector<std::string>& labelledRuns) {
    std::vector<sdfdem::PlotSeries> series;
    for (const std::string& lr : labelledRuns) {
        const auto eq = lr.rfind('=');  // the label may hold one
        if (eq == std::string::npos) throw InputError("plot: give each run as LABEL=RUN");
        auto columns = readSeries(lr.substr(eq + 1));
        const auto& phase = columns.at("phase");
        const auto& time = columns.at("time_s");
        const auto& fill = columns.at("fill_ratio");
        double t0 = NAN;
        sdfdem::PlotSeries s;
        s.label = lr.substr(0, eq);
        for (std::size_t i = 0; i < time.size(); ++i) {
            if (std::isnan(t0) && phase[i] == "stroke") t0 = std::stod(time[i]);
            if (std::isnan(t0)) continue;
            s.x.push_back(std::stod(time[i]) - t0);
            s.y.push_back(std::stod(fill[i]));
        }
        series.push_back(std::move(s));
    }
    sdfdem::PlotSpec spec;
    spec.title = title;
    spec.xLabel = "time from the start of the stroke (s)";
    spec.yLabel = "fill ratio δ";
    spec.yMin = 0.0;
    sdfdem::writePlotPng(spec, series, out);
}

/// The series of a TSV file of rows "label, kind, x, y", in the order first seen; kind is
/// points (markers), line, or fit (a dashed line). A series whose label begins with an
/// earlier one's (and a space) is drawn in its colour.
std::vector<sdfdem::PlotSeries> readTsvSeries(const fs::path& file) {
    std::ifstream in(file);
    if (!in) throw InputError(fmt::format("{}: cannot read", file.string()));
    std::vector<sdfdem::PlotSeries> series;
    std::vector<std::string> groups;  // labels that set a colour
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        std::stringstream row(line);
        std::string label, kind, x, y;
        if (!std::getline(row, label, '\t') || !std::getline(row, kind, '\t') ||
            !std::getline(row, x, '\t') || !std::getline(row, y, '\t'))
            throw InputError(
                fmt::format("{}:{}: expected label, kind, x, y", file.string(), number));
        auto it = std::find_if(series.begin(), series.end(),
                               [&](const sdfdem::PlotSeries& s) { return s.label == label; });
        if (it == series.end()) {
            series.emplace_back();
            it = series.end() - 1;
            it->label = label;
            it->line = kind != "points";
            it->markers = kind == "points";
            it->dashed = kind == "fit";
            // "λ = 2 fit: ..." takes the colour of "λ = 2": a fit looks like its data.
            std::size_t group = 0;
            while (group < groups.size() && label.rfind(groups[group] + " ", 0) != 0) ++group;
            if (group == groups.size()) groups.push_back(label);
            it->colour = sdfdem::seriesColour(group);
        }
        it->x.push_back(std::stod(x));
        it->y.push_back(std::stod(y));
    }
    return series;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"coarse_grain_measure: measurements of the coarse-grain validation runs"};
    app.require_subcommand(1);
    std::string run, out, title;
    double radius = 0, depth = 0, density = 0, from = 0.05, to = 0.25, gate = 0;
    int layers = 4;
    std::vector<std::string> runs;
    auto* diefill = app.add_subcommand("diefill", "δ and the die's packing by layer");
    diefill->add_option("run", run)->required();
    diefill->add_option("--die-radius", radius)->required();
    diefill->add_option("--depth", depth)->required();
    diefill->add_option("--layers", layers);
    double ring = 0.25e-3;
    diefill->add_option("--ring", ring, "width of the rings of the radial profile, m");
    auto* discharge = app.add_subcommand("discharge", "a silo's discharge rate");
    discharge->add_option("run", run)->required();
    discharge->add_option("--density", density)->required();
    discharge->add_option("--silo-radius", radius)->required();
    discharge->add_option("--gate-time", gate)->required();
    discharge->add_option("--from", from);
    discharge->add_option("--to", to);
    auto* heap = app.add_subcommand("heap", "a heap's angle of repose");
    heap->add_option("run", run)->required();
    heap->add_option("--pedestal-radius", radius)->required();
    double heapTime = NAN;
    heap->add_option("--time", heapTime, "measure the last snapshot at or before this time, s");
    auto* plot = app.add_subcommand("plot", "δ(t) of die fills on one picture");
    plot->add_option("out", out)->required();
    plot->add_option("--title", title);
    plot->add_option("runs", runs)->required();
    std::string tsv, xLabel, yLabel;
    auto* plotTsv = app.add_subcommand("plot-tsv", "x-y data of a TSV file on one picture");
    plotTsv->add_option("out", out)->required();
    plotTsv->add_option("data", tsv)->required();
    plotTsv->add_option("--title", title);
    plotTsv->add_option("--x-label", xLabel);
    plotTsv->add_option("--y-label", yLabel);
    CLI11_PARSE(app, argc, argv);
    try {
        if (*diefill) std::cout << measureDieFill(run, radius, depth, layers, ring) << "\n";
        if (*discharge) std::cout << measureDischarge(run, density, radius, from, to, gate) << "\n";
        if (*heap) std::cout << measureHeap(run, radius, heapTime) << "\n";
        if (*plot) plotFillRatios(out, title, runs);
        if (*plotTsv) {
            sdfdem::PlotSpec spec;
            spec.title = title;
            spec.xLabel = xLabel;
            spec.yLabel = yLabel;
            sdfdem::writePlotPng(spec, readTsvSeries(tsv), out);
        }
    } catch (const std::exception& e) {
        std::cerr << "coarse_grain_measure: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
