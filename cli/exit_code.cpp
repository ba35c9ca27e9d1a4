#include "cli/exit_code.h"

#include <csignal>
#include <cstdio>
#include <exception>
#include <new>

#include <fmt/format.h>

#include "core/error.h"
#include "core/stop_signal.h"

namespace sdfdem::cli {

namespace {

/// A message as long as a screen can show: a value echoed from the input (a 10 MB string in a
/// scenario, a line of binary garbage) is cut, and the message says by how much.
std::string screenful(const std::string& text) {
    constexpr std::size_t kMost = 2000;
    if (text.size() <= kMost) return text;
    std::size_t cut = kMost;
    while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // UTF-8
    return text.substr(0, cut) + fmt::format("… ({} more bytes not shown)", text.size() - cut);
}

}  // namespace

void printError(const std::string& program, const std::string& what, const std::string& hint) {
    std::fprintf(stderr, "%s: error: %s\n", program.c_str(), screenful(what).c_str());
    if (!hint.empty()) std::fprintf(stderr, "  hint: %s\n", screenful(hint).c_str());
}

namespace {

// Exit 3: not the user's fault, so no "error:" that asks them to change their input.
int internalError(const std::string& program, const std::string& what, const char* hint) {
    std::fprintf(stderr, "%s: internal error: %s\n  hint: %s\n", program.c_str(),
                 screenful(what).c_str(), hint);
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
