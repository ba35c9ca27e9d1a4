// The error tiers of sdfdem and the exit codes they give, the same in every program
// (docs/design.md, "Programs and exit codes"; cli/exit_code.h maps them).
//
// 1. Bad user input throws one of three classes. The message says what is wrong and where; the
//    hint says how to fix it. Programs print both and exit with the class's code:
//      InputError   exit 1  the file was read, but what it holds is bad (a mesh with no faces,
//                           a grid with NaN, a checkpoint whose arrays disagree)
//      FileError    exit 2  a file cannot be opened, is not of its format (cut short, not
//                           parsable, not a level set), or an output cannot be written
//      UsageError   exit 2  the command line or a setting is bad
// 2. Broken programmer invariants use SDFDEM_ASSERT, which stays on in every build type
//    (Release included) because a DEM run that continues after a broken invariant is quietly
//    wrong, and quietly wrong is the one thing this project must never be. Any other exception
//    reaching a program's main is an internal error (exit 3).
#pragma once

#include <stdexcept>
#include <string>

namespace sdfdem {

/// The exit codes of every sdfdem program; a stop by a signal exits 128 + its number
/// (core/stop_signal.h).
namespace exit_code {
constexpr int kOk = 0;
constexpr int kBadData = 1;   ///< bad input data, or a check that failed
constexpr int kBadUsage = 2;  ///< bad usage, an unreadable input, an unwritable output
constexpr int kInternal = 3;  ///< any other exception: a bug to report
}  // namespace exit_code

/// Bad input data: a readable file whose contents are wrong (no faces, NaN coordinates).
class InputError : public std::runtime_error {
  public:
    /// @param what  what is wrong and where (file, line, key, value)
    /// @param hint  how the user can fix it; may be empty
    explicit InputError(const std::string& what, std::string hint = {})
        : std::runtime_error(what), hint_(std::move(hint)) {}
    const std::string& hint() const { return hint_; }
    virtual int exitCode() const { return exit_code::kBadData; }

  private:
    std::string hint_;
};

/// A file that cannot be opened, is not of the format it should be (truncated, unparsable, a
/// fog volume where a level set belongs), or an output that cannot be written.
class FileError : public InputError {
  public:
    using InputError::InputError;
    int exitCode() const override { return exit_code::kBadUsage; }
};

/// Bad usage: an unknown flag, an invalid value of a flag or a scenario setting, an output
/// directory that cannot be written.
class UsageError : public InputError {
  public:
    using InputError::InputError;
    int exitCode() const override { return exit_code::kBadUsage; }
};

/// The work stopped because a stop signal arrived (core/stop_signal.h). Programs exit with
/// 128 + the signal's number, as shells do for a process the signal ended.
class Interrupted : public std::runtime_error {
  public:
    Interrupted() : std::runtime_error("interrupted") {}
};

[[noreturn]] void assertionFailed(const char* expr, const char* file, int line, const char* msg);

}  // namespace sdfdem

#define SDFDEM_ASSERT(expr, msg) \
    ((expr) ? (void)0 : ::sdfdem::assertionFailed(#expr, __FILE__, __LINE__, msg))
