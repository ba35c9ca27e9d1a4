// sweep_compare: several die-fill sweeps (each a folder holding the sweep.csv `sdfdem sweep`
// wrote) drawn on one plot of δ against shoe speed, each with its critical-velocity fit
// (critical_velocity_fit.h), and a table of the fits on stdout. docs/diefill.md draws the
// cohesion levels and the suction fill with it.
//
// Usage: sweep_compare --title T -o plot.png "k_c = 0=out/sweep_0" "k_c = 1e6=out/sweep_1e6" …
//        (each argument LABEL=DIR; the last '=' separates them)
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "imaging/colormap.h"
#include "imaging/plot.h"
#include "solver/diefill/critical_velocity_fit.h"

namespace {

struct Sweep {
    std::string label;
    std::vector<double> speed, fill;
};

/// The ok rows of DIR/sweep.csv (shoe_speed_m_s, fill_ratio, …, ok, …).
Sweep readSweep(const std::string& label, const std::filesystem::path& dir) {
    std::ifstream in(dir / "sweep.csv");
    if (!in) throw std::runtime_error(fmt::format("no sweep.csv in {}", dir.string()));
    Sweep s{label, {}, {}};
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream row(line);
        for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
        if (cells.size() < 5 || cells[4] != "1") continue;
        s.speed.push_back(std::stod(cells[0]));
        s.fill.push_back(std::stod(cells[1]));
    }
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"δ(v) of several die-fill sweeps on one plot, with their fits"};
    std::string title = "Fill ratio against shoe speed", output = "sweeps.png";
    std::vector<std::string> sweeps;
    app.add_option("--title", title, "plot title");
    app.add_option("-o,--output", output, "the PNG to write");
    app.add_option("sweeps", sweeps, "LABEL=DIR, one per sweep")->required();
    CLI11_PARSE(app, argc, argv);
    try {
        std::vector<sdfdem::PlotSeries> series;
        double vMin = 1e9, vMax = 0.0;
        std::vector<std::pair<Sweep, sdfdem::CriticalVelocityFit>> fits;
        for (const std::string& arg : sweeps) {
            const auto eq = arg.rfind('=');
            if (eq == std::string::npos) throw std::runtime_error("expected LABEL=DIR: " + arg);
            const Sweep s = readSweep(arg.substr(0, eq), arg.substr(eq + 1));
            for (double v : s.speed) vMin = std::min(vMin, v), vMax = std::max(vMax, v);
            fits.emplace_back(s, sdfdem::fitCriticalVelocity(s.speed, s.fill));
        }
        for (std::size_t k = 0; k < fits.size(); ++k) {
            const auto& [s, fit] = fits[k];
            const sdfdem::Rgb colour = sdfdem::seriesColour(k);
            sdfdem::PlotSeries points{s.label, s.speed, s.fill};
            points.line = false;
            points.markers = true;
            points.colour = colour;
            series.push_back(points);
            std::string row = fmt::format("{:<28}", s.label);
            for (std::size_t i = 0; i < s.speed.size(); ++i)
                row += fmt::format("  δ({:g}) = {:.3f}", s.speed[i], s.fill[i]);
            if (!fit.ok()) {
                fmt::print("{}  fit: {}\n", row, fit.message);
                continue;
            }
            fmt::print("{}  v_c = {:.3f} ± {:.3f} m/s, n = {:.2f} ± {:.2f}\n", row, fit.vc,
                       fit.vcStdError, fit.n, fit.nStdError);
            const auto [v, delta] =
                sdfdem::sampleCriticalVelocityLaw(fit.vc, fit.n, 0.8 * vMin, 1.25 * vMax);
            sdfdem::PlotSeries law{fmt::format("fit: v_c = {:.3f} m/s, n = {:.2f}", fit.vc, fit.n),
                                   v, delta};
            law.dashed = true;
            law.colour = colour;
            series.push_back(law);
        }
        sdfdem::PlotSpec spec;
        spec.title = title;
        spec.xLabel = "shoe speed v (m/s)";
        spec.yLabel = "fill ratio δ";
        spec.logX = spec.logY = true;
        sdfdem::writePlotPng(spec, series, output);
        fmt::print("plot: {}\n", output);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sweep_compare: %s\n", e.what());
        return 1;
    }
    return 0;
}
