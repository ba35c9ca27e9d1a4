// Reading and writing .vdb files of named grids (OpenVDB's io::File), with sdfdem's error
// tiers: anything unreadable becomes a FileError that names the file and the grid.
//
// Example:
//   writeGridFile("die.vdb", {grid});                      // atomic: temp file + rename
//   AtomicFile vdb("die.vdb");  writeGrids(vdb, {grid});   // committed by the caller
//   openvdb::GridBase::Ptr g = readGridFile("die.vdb", "die");
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>

#include "core/atomic_file.h"

namespace sdfdem {

/// openvdb::initialize(), once per process; every function here calls it.
void initializeOpenVdb();

/// Writes `grids` to `path` through a temporary file in the same directory, renamed into
/// place when complete. Throws UsageError if the directory is not writable, FileError if a
/// write fails (a full disk): then `path` keeps what it held.
void writeGridFile(const std::filesystem::path& path, const openvdb::GridCPtrVec& grids);

/// Writes `grids` into `out`'s temporary file, for a caller that commits it with its other
/// outputs (AtomicFile::commitAll). Throws FileError if a write fails.
void writeGrids(AtomicFile& out, const openvdb::GridCPtrVec& grids);

/// Names and value types of the grids in a file, in file order.
struct GridListing {
    std::string name;
    std::string valueType;  ///< "float", "vec3s", ...
    std::string gridClass;  ///< "level set", "fog volume", ...
    /// Bytes the grid took in memory when OpenVDB wrote it (its file_mem_bytes metadata), far
    /// more than its compressed file; 0 when the writer did not record it.
    std::uint64_t memoryBytes = 0;
};
std::vector<GridListing> listGrids(const std::filesystem::path& path);

/// Reads one grid. An empty `name` takes the file's only grid, or its first float grid.
/// Throws FileError for a missing, unreadable or truncated file, InputError for an unknown name
/// (the message lists the names in the file).
openvdb::GridBase::Ptr readGridFile(const std::filesystem::path& path, const std::string& name);

}  // namespace sdfdem
