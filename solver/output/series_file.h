// series.csv: one row of run figures per series interval, for a spreadsheet or a plot.
// Rows are appended and flushed as the run goes, so a long run can be watched; a restart
// first drops the rows written after its checkpoint, so the file reads as one run.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "solver/engine/simulation.h"

namespace sdfdem {

/// The columns of the walls' loads (WallLoad), six per wall in [[wall]] order:
/// "<wall>_fx_N,<wall>_fy_N,<wall>_fz_N,<wall>_tx_Nm,<wall>_ty_Nm,<wall>_tz_Nm", the wall's
/// name with anything but letters, digits and '_' written as '_'. Empty without walls.
std::string wallLoadHeader(const std::vector<Wall>& walls);
/// Their values at the last force evaluation (zeros before the first).
std::string wallLoadValues(const Simulation& sim);

class SeriesFile {
  public:
    /// Starts a new file with its header; `extraHeader` names columns a job adds (may be empty).
    static SeriesFile create(const std::filesystem::path& path, const std::string& extraHeader);
    /// Keeps the rows with step ≤ `step`, then appends.
    static SeriesFile resume(const std::filesystem::path& path, std::uint64_t step,
                             const std::string& extraHeader);
    ~SeriesFile();
    SeriesFile(SeriesFile&& o) noexcept : path_(std::move(o.path_)), file_(o.file_) {
        o.file_ = nullptr;
    }
    SeriesFile(const SeriesFile&) = delete;
    SeriesFile& operator=(const SeriesFile&) = delete;

    /// One row; `extraValues` are the job's columns, comma-separated (may be empty).
    void append(const Simulation& sim, const std::string& extraValues = {});

    static std::string header(const std::string& extraHeader);

  private:
    SeriesFile(std::filesystem::path path, std::FILE* file) : path_(std::move(path)), file_(file) {}
    std::filesystem::path path_;
    std::FILE* file_ = nullptr;
};

}  // namespace sdfdem
