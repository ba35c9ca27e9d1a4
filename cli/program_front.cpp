#include "cli/program_front.h"

#include <algorithm>
#include <string>

#include "core/build_info.h"
#include "core/launcher_processes.h"
#include "core/thread_count.h"

namespace sdfdem::cli {

ProgramFront::ProgramFront(std::string program, CLI::App& app)
    : program_(std::move(program)), speaker_(program_), app_(app) {
    app_.set_version_flag("--version", versionLine(program_));
}

void ProgramFront::addThreadsFlag(CLI::App& where, const std::string& help) {
    threadsOptions_.push_back(where.add_option("--threads", threads_, help));
}

void ProgramFront::addQuietFlag(CLI::App& where, const std::string& help) {
    where.add_flag("-q,--quiet", quiet_, help);
}

void ProgramFront::runAsRank(int rank, int ranks) {
    isRank_ = true;
    if (rank > 0)
        speaker_ =
            program_ + " (rank " + std::to_string(rank) + " of " + std::to_string(ranks) + ")";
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
        // CLI11 prints the help, the version or what is wrong with the command line; rank 0
        // of an MPI run says it for every rank, as they all parsed the same line.
        const int code = speaker_ == program_ ? app_.exit(e) : e.get_exit_code();
        return code == 0 ? exit_code::kOk : exit_code::kBadUsage;
    }
    return runWithExitCodes(
        speaker_,
        [&] {
            if (!isRank_) refuseSeveralLauncherProcesses(program_);
            limitThreads();
            return body();
        },
        stopNote_);
}

}  // namespace sdfdem::cli
