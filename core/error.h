// The two tiers of errors in sdfdem (DESIGN.md, "Rules of the house").
//
// 1. Bad user input — a file, a flag, a scenario key — throws InputError (exit code 1: the data
//    is bad) or UsageError (exit code 2: the command line or a setting is bad). The message says
//    what is wrong and where; the hint says how to fix it. Programs print both and exit.
// 2. Broken programmer invariants use SDFDEM_ASSERT, which stays on in every build type
//    (Release included) because a DEM run that continues after a broken invariant is quietly
//    wrong, and quietly wrong is the one thing this project must never be.
#pragma once

#include <stdexcept>
#include <string>

namespace sdfdem {

/// Bad input data: an unreadable or malformed file, a mesh with no faces, NaN coordinates.
class InputError : public std::runtime_error {
public:
    /// @param what  what is wrong and where (file, line, key, value)
    /// @param hint  how the user can fix it; may be empty
    explicit InputError(const std::string& what, std::string hint = {})
        : std::runtime_error(what), hint_(std::move(hint)) {}
    const std::string& hint() const { return hint_; }
    virtual int exitCode() const { return 1; }

private:
    std::string hint_;
};

/// Bad usage: an unknown flag, an invalid value of a flag, an output that cannot be written.
class UsageError : public InputError {
public:
    using InputError::InputError;
    int exitCode() const override { return 2; }
};

/// The user asked to stop (Ctrl-C). Programs exit with 130, as shells do for SIGINT.
class Interrupted : public std::runtime_error {
public:
    Interrupted() : std::runtime_error("interrupted") {}
};

[[noreturn]] void assertionFailed(const char* expr, const char* file, int line, const char* msg);

}  // namespace sdfdem

#define SDFDEM_ASSERT(expr, msg) \
    ((expr) ? (void)0 : ::sdfdem::assertionFailed(#expr, __FILE__, __LINE__, msg))
