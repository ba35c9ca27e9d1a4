#include "cli/exit_code.h"

#include <csignal>
#include <cstdio>
#include <exception>
#include <new>

#include "core/error.h"
#include "core/stop_signal.h"

namespace sdfdem::cli {

void printError(const std::string& program, const std::string& what, const std::string& hint) {
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), what.c_str());
    if (!hint.empty()) std::fprintf(stderr, "  hint: %s\n", hint.c_str());
}

namespace {

// Exit 3: not the user's fault, so no "error:" that asks them to change their input.
int internalError(const std::string& program, const std::string& what, const char* hint) {
    std::fprintf(stderr, "%s: internal error: %s\n  hint: %s\n", program.c_str(), what.c_str(),
                 hint);
    return exit_code::kInternal;
}

}  // namespace

int runWithExitCodes(const std::string& program, const std::function<int()>& body,
                     const std::string& stopNote) {
    const char* report = "please report this with the command line that caused it";
    try {
        return body();
    } catch (const InputError& e) {  // FileError and UsageError too: each knows its code
        printError(program, e.what(), e.hint());
        return e.exitCode();
    } catch (const Interrupted&) {
        const int signal = stopSignal() != 0 ? stopSignal() : SIGINT;
        std::fprintf(stderr, "%s: stopped by %s%s%s\n", program.c_str(), stopSignalName(signal),
                     stopNote.empty() ? "" : "; ", stopNote.c_str());
        return stopExitCode();
    } catch (const std::bad_alloc&) {
        return internalError(program, "out of memory",
                             "the work needs more memory than this machine could give it");
    } catch (const std::exception& e) {
        return internalError(program, e.what(), report);
    } catch (...) {
        return internalError(program, "an exception of unknown type", report);
    }
}

}  // namespace sdfdem::cli
