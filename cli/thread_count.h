// The --threads count, checked in one place for every program.
#pragma once

#include <string>

namespace sdfdem::cli {

/// The thread count to use for `--threads requested`: 0 stays 0 (every core); a negative
/// count throws UsageError; a count above the machine's hardware threads is lowered to them,
/// with a warning on stderr ("PROGRAM: warning: ..."; --quiet silences progress, not
/// warnings), since more threads than cores only slow the work down: a DEM step waits for its
/// slowest thread, and a thread that shares a core is slow.
int checkedThreadCount(int requested, const std::string& program);

/// The hardware threads of this machine (std::thread::hardware_concurrency), at least 1.
int hardwareThreads();

}  // namespace sdfdem::cli
