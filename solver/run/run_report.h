// How `sdfdem run` ends: one line on how far it got, a warning when its results cannot be
// trusted, how to continue a run a stop signal ended, and the exit code that says which.
#pragma once

#include "solver/run/run_job.h"

namespace sdfdem {

/// Prints "done: N steps in T s; results in DIR" on stdout (unless `quiet`; "stopped by
/// SIGTERM after ..." for a stopped run), then on stderr what is wrong, and returns the exit
/// code: exit_code::kBadData when the mass balance failed or particles entered a wall, 128 +
/// the signal when a stop signal ended the run (its checkpoint continues it), else kOk.
int reportRunEnd(const RunResult& result, bool quiet);
/// The exit code reportRunEnd() returns, without printing anything (the ranks of an MPI run
/// but rank 0, which reports for all).
int runExitCode(const RunResult& result);

}  // namespace sdfdem
