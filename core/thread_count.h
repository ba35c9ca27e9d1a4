// Thread counts, checked in one place for every program: `--threads N` of all three and the
// scenario's [simulation] threads.
//
// Example:
//   const int n = checkedThreadCount(requested, "sdfcheck");   // "--threads 64" → 2 on 2 cores
//   const int m = checkedThreadCount(s.threads, "sdfdem", "drop.toml: [simulation] threads =");
#pragma once

#include <string>

namespace sdfdem {

/// The thread count to use for a requested one: 0 stays 0 (every core); a negative count
/// throws UsageError; a count above the machine's hardware threads is lowered to them, with a
/// warning on stderr ("PROGRAM: warning: ..."; --quiet silences progress, not warnings), since
/// more threads than cores only slow the work down (a DEM step waits for its slowest thread,
/// and a thread that shares a core is slow) and TBB cannot make tens of thousands of them.
/// @param requested  the count asked for
/// @param program    the program's name, which starts the warning
/// @param setting    what asked for it, as the messages name it: "--threads" or
///                   "FILE: [simulation] threads ="
int checkedThreadCount(int requested, const std::string& program,
                       const std::string& setting = "--threads");

/// The hardware threads of this machine (std::thread::hardware_concurrency), at least 1.
int hardwareThreads();

}  // namespace sdfdem
