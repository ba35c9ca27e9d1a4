// diefill_snapshot: reads the last snapshot of an sdfdem run of bench/diefill.
//
//   diefill_snapshot count RUN [--die-radius 0.008 --depth 0.0125]
//       the spheres whose centre is in the cylinder die (radius R about the z axis, between the
//       floor at −depth and the table top z = 0), the count LIGGGHTS's count(all,die) gives on
//       its side. Prints "in_die N particles M time T".
//   diefill_snapshot bed RUN --toml bed.toml --data bed.data [--shift-x DX]
//       the particles' positions (moved by DX along x) and diameters as a starting bed for both
//       codes, in the form of make_bed: an sdfdem [[insertion]] list (one per diameter) and a
//       LIGGGHTS data file. bench/wall_complexity starts every run from the settled bed of
//       bench/diefill moved with its shoe over the die (DX = 0.033).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "core/error.h"
#include "solver/output/hdf5_file.h"

namespace fs = std::filesystem;
using sdfdem::InputError;

namespace {

struct Snapshot {
    double time = 0;
    std::vector<double> position, radius;  // N × 3, N
};

/// The run's last snapshot (snapshots/NNNNNN.h5, numbered in time order).
Snapshot lastSnapshot(const fs::path& run) {
    std::vector<fs::path> files;
    if (fs::is_directory(run / "snapshots"))
        for (const auto& e : fs::directory_iterator(run / "snapshots"))
            if (e.path().extension() == ".h5") files.push_back(e.path());
    if (files.empty()) throw InputError(fmt::format("{}: no snapshots/NNNNNN.h5", run.string()));
    const auto f = sdfdem::Hdf5File::openReadOnly(*std::max_element(files.begin(), files.end()));
    Snapshot s;
    s.time = f.readAttributeDouble("/", "time");
    s.position = f.readDoubles("/position");
    s.radius = f.readDoubles("/radius");
    if (s.position.size() != 3 * s.radius.size())
        throw InputError(fmt::format("{}: position and radius disagree", run.string()));
    return s;
}

void count(const Snapshot& s, double radius, double depth) {
    std::size_t inDie = 0;
    for (std::size_t i = 0; i < s.radius.size(); ++i) {
        const double x = s.position[3 * i], y = s.position[3 * i + 1], z = s.position[3 * i + 2];
        if (x * x + y * y < radius * radius && z < 0.0 && z > -depth) ++inDie;
    }
    fmt::print("in_die {} particles {} time {}\n", inDie, s.radius.size(), s.time);
}

/// Writes through a temporary name, renamed when complete.
template <class Write>
void writeFile(const fs::path& path, const Write& write) {
    const fs::path tmp = path.string() + ".tmp";
    {
        std::ofstream out(tmp);
        if (!out) throw InputError(fmt::format("{}: cannot write", tmp.string()));
        write(out);
        if (!out.flush()) throw InputError(fmt::format("{}: write failed", tmp.string()));
    }
    fs::rename(tmp, path);
}

void bed(Snapshot s, double shiftX, const fs::path& toml, const fs::path& data) {
    for (std::size_t i = 0; i < s.radius.size(); ++i) s.position[3 * i] += shiftX;
    std::map<double, std::vector<std::size_t>> byDiameter;  // sdfdem: one list per diameter
    for (std::size_t i = 0; i < s.radius.size(); ++i) byDiameter[2 * s.radius[i]].push_back(i);
    writeFile(toml, [&](std::ofstream& out) {
        int n = 0;
        for (const auto& [d, members] : byDiameter) {
            out << fmt::format("[[insertion]]\nname = \"bed {}\"\nmaterial = \"glass\"\n", ++n);
            out << fmt::format("diameter = {:.17g}\npattern = \"list\"\npositions = [\n", d);
            for (std::size_t i : members)
                out << fmt::format("  [{:.17g}, {:.17g}, {:.17g}],\n", s.position[3 * i],
                                   s.position[3 * i + 1], s.position[3 * i + 2]);
            out << "]\n";
        }
    });
    writeFile(data, [&](std::ofstream& out) {
        out << fmt::format("LIGGGHTS data file: a bed of {} spheres at t = {} s\n\n",
                           s.radius.size(), s.time);
        out << fmt::format("{} atoms\n2 atom types\n\n", s.radius.size());
        out << "-0.072 0.072 xlo xhi\n-0.032 0.032 ylo yhi\n-0.021 0.040 zlo zhi\n\nAtoms\n\n";
        for (std::size_t i = 0; i < s.radius.size(); ++i)
            out << fmt::format("{} 1 {:.17g} 2500 {:.17g} {:.17g} {:.17g}\n", i + 1,
                               2 * s.radius[i], s.position[3 * i], s.position[3 * i + 1],
                               s.position[3 * i + 2]);
    });
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"the last snapshot of a bench/diefill run: spheres in the die, or a bed"};
    app.require_subcommand(1);
    std::string run, toml, data;
    double radius = 0.008, depth = 0.0125, shiftX = 0.0;
    auto* countCmd = app.add_subcommand("count", "spheres in the cylinder die");
    countCmd->add_option("run", run, "the sdfdem output folder")->required();
    countCmd->add_option("--die-radius", radius, "m")->check(CLI::PositiveNumber);
    countCmd->add_option("--depth", depth, "m: the floor is at z = -depth")
        ->check(CLI::PositiveNumber);
    auto* bedCmd = app.add_subcommand("bed", "the particles as a starting bed for both codes");
    bedCmd->add_option("run", run, "the sdfdem output folder")->required();
    bedCmd->add_option("--toml", toml, "sdfdem [[insertion]] lists")->required();
    bedCmd->add_option("--data", data, "LIGGGHTS data file")->required();
    bedCmd->add_option("--shift-x", shiftX, "m: moves the bed along x");
    CLI11_PARSE(app, argc, argv);
    try {
        const Snapshot s = lastSnapshot(run);
        if (countCmd->parsed())
            count(s, radius, depth);
        else
            bed(s, shiftX, toml, data);
    } catch (const std::exception& e) {
        std::cerr << "diefill_snapshot: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
