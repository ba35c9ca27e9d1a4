// Stop signals: SIGINT (Ctrl-C), SIGTERM (what cluster schedulers send before a kill) and
// SIGHUP (the terminal went away) ask a long run to stop cleanly instead of killing it.
//
// A program that polls for them (through Progress::wasInterrupted(), deep in the solver and
// in mesh2sdf) installs the handlers; the first signal is remembered, the work stops at its
// next safe point, and the program exits with stopExitCode(): 130, 143 or 129, what a shell
// reports for a process the signal ended. A second stop signal ends the process at once, for
// work that is slow to reach a safe point.
#pragma once

namespace sdfdem {

/// Makes SIGINT, SIGTERM and SIGHUP record the signal instead of ending the process.
void installStopSignalHandlers();

/// The first stop signal that arrived since installStopSignalHandlers(), 0 if none.
int stopSignal();

/// True once a stop signal arrived.
inline bool stopRequested() {
    return stopSignal() != 0;
}

/// 128 + stopSignal() (SIGINT 130, SIGTERM 143, SIGHUP 129); 130 if none arrived, for work
/// that was interrupted in another way.
int stopExitCode();

/// "SIGINT", "SIGTERM", "SIGHUP", or "a stop signal" for any other number.
const char* stopSignalName(int signal);

}  // namespace sdfdem
