// A .vdb without sdfdem's checksum (another tool's grid) is read by OpenVDB in a child process
// first, under a memory and a time limit, before the program reads it itself.
//
// OpenVDB 10.0 trusts the sizes and lengths a file gives: a damaged file can make it allocate
// terabytes, spend minutes filling gigabytes, read past its buffers or crash (found by fuzzing;
// fuzz/upstream/openvdb/). sdfdem's own grids carry a SHA-256 that is checked before OpenVDB
// parses them (grid_io.cpp); for any other grid the only way to know that OpenVDB survives it
// is to let a process that may die try first. The child (fork) opens the file and reads every
// grid; when it crashes, runs out of its memory or out of time, or OpenVDB throws, the file
// is refused (with OpenVDB's message for the last), and when it reads it, the caller does. A grid
// is read twice, once by the child: only for grids sdfdem did not write.
//
// Example:
//   probeForeignGrid("from_houdini.vdb", {});   // FileError when OpenVDB cannot survive it
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>

namespace sdfdem {

/// Limits on the child that reads the grid. Defaults scale with the file: a grid in memory is
/// rarely more than a few times its (compressed) file.
struct ForeignGridProbeOptions {
    double seconds = 0.0;     ///< 0: 10 s + 1 s per 10 MB of file
    std::uint64_t bytes = 0;  ///< extra address space for the child; 0: 256 MiB + 32 × file
};

/// Throws FileError, naming the file and what happened to the reader (the signal that ended
/// it, the memory limit, the time limit, OpenVDB's error), when OpenVDB cannot read `path` in
/// a child process within the limits; Interrupted when a stop signal arrives meanwhile.
/// Returns when the child read every grid.
void probeForeignGrid(const std::filesystem::path& path, const ForeignGridProbeOptions& options);

/// How many child processes probeForeignGrid has started in this process (for the report of a
/// run, and for tests of who calls it).
std::size_t foreignGridProbesStarted();

}  // namespace sdfdem
