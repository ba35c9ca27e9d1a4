// Which build wrote an sdfdem HDF5 file: the root attributes `sdfdem_version`, `sdfdem_commit`
// and `sdfdem_simd` of every snapshot, checkpoint.h5 and diefill.h5 (docs/output.md), and the
// same for summary.json. A restart compares the checkpoint's build with its own
// (run/checkpoint.h, checkpointBuildVerdict).
//
// Example:
//   writeBuildAttributes(file);                  // the running build's
//   const BuildRecord b = readBuildAttributes(file);
//   if (!b.recorded) …;                          // a file from before builds were recorded
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "solver/output/hdf5_file.h"

namespace sdfdem {

/// A build as a file records it.
struct BuildRecord {
    bool recorded = false;  ///< false: the file has no build attributes
    std::string version, commit, simd;
};

/// The running build: buildVersion(), buildCommit(), SDFDEM_SIMD_LEVEL.
BuildRecord thisBuild();

/// Writes the build's attributes on the file's root (the running build's by default); nothing
/// when `build.recorded` is false.
void writeBuildAttributes(Hdf5File& file, const BuildRecord& build = thisBuild());

/// Reads them; `recorded` is false when the file has none.
BuildRecord readBuildAttributes(const Hdf5File& file);

/// {"program": "sdfdem", "version", "commit", "simd"} of the running build, for summary.json.
nlohmann::json buildJson();

}  // namespace sdfdem
