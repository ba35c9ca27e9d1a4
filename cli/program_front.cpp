#include "cli/program_front.h"

#include <algorithm>

#include "core/build_info.h"
#include "core/launcher_processes.h"
#include "core/thread_count.h"

namespace sdfdem::cli {

ProgramFront::ProgramFront(std::string program, CLI::App& app)
    : program_(std::move(program)), app_(app) {
    app_.set_version_flag("--version", versionLine(program_));
}

void ProgramFront::addThreadsFlag(CLI::App& where, const std::string& help) {
    threadsOptions_.push_back(where.add_option("--threads", threads_, help));
}

void ProgramFront::addQuietFlag(CLI::App& where, const std::string& help) {
    where.add_flag("-q,--quiet", quiet_, help);
}

bool ProgramFront::threadsGiven() const {
    return std::any_of(threadsOptions_.begin(), threadsOptions_.end(),
                       [](const CLI::Option* o) { return o->count() > 0; });
}

void ProgramFront::limitThreads() {
    if (!threadsGiven()) return;
    threads_ = checkedThreadCount(threads_, program_);
    if (threads_ > 0) {
        threadLimit_ = std::make_unique<tbb::global_control>(
            tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads_));
    }
}

int ProgramFront::run(int argc, char** argv, const std::function<int()>& body) {
    try {
        app_.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11 prints the help, the version or what is wrong with the command line.
        return app_.exit(e) == 0 ? exit_code::kOk : exit_code::kBadUsage;
    }
    return runWithExitCodes(
        program_,
        [&] {
            refuseSeveralLauncherProcesses(program_);
            limitThreads();
            return body();
        },
        stopNote_);
}

}  // namespace sdfdem::cli
