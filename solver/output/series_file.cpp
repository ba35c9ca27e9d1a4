#include "solver/output/series_file.h"

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {

std::string SeriesFile::header(const std::string& extraHeader) {
    std::string h =
        "time_s,step,kinetic_energy_J,pair_contacts,wall_contacts,max_overlap_over_r,"
        "particles,inserted,lost,inside_walls";
    if (!extraHeader.empty()) h += "," + extraHeader;
    return h;
}

std::string wallLoadHeader(const std::vector<Wall>& walls) {
    std::string h;
    for (const Wall& w : walls) {
        std::string name = w.name;
        for (char& c : name)
            if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
        for (const char* column : {"fx_N", "fy_N", "fz_N", "tx_Nm", "ty_Nm", "tz_Nm"})
            h += fmt::format("{}{}_{}", h.empty() ? "" : ",", name, column);
    }
    return h;
}

std::string wallLoadValues(const Simulation& sim) {
    const std::vector<WallLoad>& loads = sim.statistics().wallLoads;
    std::string row;
    for (std::size_t w = 0; w < sim.walls().size(); ++w) {
        const WallLoad load = w < loads.size() ? loads[w] : WallLoad{};
        for (const double v : {load.force.x(), load.force.y(), load.force.z(), load.torque.x(),
                               load.torque.y(), load.torque.z()})
            row += fmt::format("{}{:.17g}", row.empty() ? "" : ",", v);
    }
    return row;
}

namespace {

// Rows are flushed as they are written: a failed write (a full disk) shows at the flush at the
// latest, and stops the run with the file named rather than leaving a series with rows missing.
void flushOrThrow(std::FILE* f, const std::filesystem::path& path) {
    if (std::fflush(f) != 0 || std::ferror(f)) {
        throw FileError(fmt::format("cannot write '{}': {}", path.string(), std::strerror(errno)),
                        "free space on the disk, or choose an output on another disk");
    }
}

}  // namespace

SeriesFile SeriesFile::create(const std::filesystem::path& path, const std::string& extraHeader) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw UsageError(fmt::format("cannot write {}", path.string()), "check the -o folder");
    SeriesFile file(path, f);
    std::fprintf(f, "%s\n", header(extraHeader).c_str());
    flushOrThrow(f, path);
    return file;
}

SeriesFile SeriesFile::resume(const std::filesystem::path& path, std::uint64_t step,
                              const std::string& extraHeader) {
    std::ifstream in(path);
    if (!in) return create(path, extraHeader);
    std::string line, kept;
    std::getline(in, line);
    kept = header(extraHeader) + "\n";
    while (std::getline(in, line)) {
        std::stringstream row(line);
        std::string t, s;
        if (!std::getline(row, t, ',') || !std::getline(row, s, ',')) continue;
        if (std::stoull(s) <= step) kept += line + "\n";
    }
    in.close();
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw UsageError(fmt::format("cannot write {}", path.string()), "check the -o folder");
    SeriesFile file(path, f);
    std::fputs(kept.c_str(), f);
    flushOrThrow(f, path);
    return file;
}

SeriesFile::~SeriesFile() {
    if (file_) std::fclose(file_);
}

void SeriesFile::append(const Simulation& sim, const std::string& extraValues) {
    const StepStatistics& st = sim.statistics();
    // %.17g keeps every double exactly, so two runs' series can be compared byte for byte.
    std::fprintf(file_, "%.17g,%llu,%.17g,%llu,%llu,%.17g,%zu,%llu,%zu,%llu", sim.time(),
                 static_cast<unsigned long long>(sim.stepCount()), sim.particles().kineticEnergy(),
                 static_cast<unsigned long long>(st.pairContacts),
                 static_cast<unsigned long long>(st.wallContacts), st.maxOverlapRatio,
                 sim.particleCount(), static_cast<unsigned long long>(sim.insertedCount()),
                 sim.lost().size(), static_cast<unsigned long long>(st.insideWalls));
    if (!extraValues.empty()) std::fprintf(file_, ",%s", extraValues.c_str());
    std::fputc('\n', file_);
    flushOrThrow(file_, path_);
}

}  // namespace sdfdem
