// One mapping from what a program's body ends with to its exit code, the same for every sdfdem
// program (the table is in docs/design.md, "Programs and exit codes"):
//   0  ok
//   1  bad input data (InputError), or a check that failed (the body returns it)
//   2  bad usage (UsageError), an unreadable input or an unwritable output (FileError)
//   3  internal error: any other exception
//   130 / 143 / 129  stopped by SIGINT / SIGTERM / SIGHUP (Interrupted)
#pragma once

#include <functional>
#include <string>

namespace sdfdem::cli {

/// Runs `body` and returns what it returns. An exception it throws becomes its tier's exit code
/// after a message on stderr: "PROGRAM: error: WHAT" and "  hint: HINT" for bad input,
/// "PROGRAM: internal error: WHAT" for any other exception, "PROGRAM: stopped by SIGTERM".
/// @param stopNote  said after "PROGRAM: stopped by SIGINT" when the body throws Interrupted,
///                  e.g. "nothing was written"; may be empty
int runWithExitCodes(const std::string& program, const std::function<int()>& body,
                     const std::string& stopNote = {});

/// "PROGRAM: error: WHAT", then "  hint: HINT" unless the hint is empty, on stderr.
void printError(const std::string& program, const std::string& what, const std::string& hint);

}  // namespace sdfdem::cli
