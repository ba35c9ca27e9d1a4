// The front door of an sdfdem program: the flags every program has, and one way from the
// command line to an exit code.
//
// Example (a program's whole main):
//   CLI::App app{"mesh2sdf: ..."};
//   cli::ProgramFront front("mesh2sdf", app);   // --version: "mesh2sdf 0.1.0 (commit …)"
//   front.addThreadsFlag(app, "worker threads (default: all cores)");
//   front.addQuietFlag(app, "print only warnings and errors");
//   app.add_option(...);                               // the program's own flags
//   return front.run(argc, argv, [&] { ...; return exit_code::kOk; });
#pragma once

#include <tbb/global_control.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/exit_code.h"
#include "core/error.h"

namespace sdfdem::cli {

class ProgramFront {
  public:
    /// Adds --version to `app`, which prints "PROGRAM VERSION (commit COMMIT)" (versionLine).
    ProgramFront(std::string program, CLI::App& app);

    /// Adds --threads N to `where` (the app or one of its subcommands). After parsing, run()
    /// checks the count (checkedThreadCount) and limits TBB's threads to it.
    void addThreadsFlag(CLI::App& where, const std::string& help);
    /// Adds -q,--quiet to `where`; it may be added to several subcommands.
    void addQuietFlag(CLI::App& where, const std::string& help);

    /// Whether --threads was given, and its checked count (0: every core); valid in the body.
    bool threadsGiven() const;
    int threads() const { return threads_; }
    bool quiet() const { return quiet_; }

    /// This process is rank `rank` of an MPI run of `ranks` processes that share the work: the
    /// launcher's processes are not refused, and the other ranks' messages say which they are
    /// ("sdfdem (rank 2 of 4): error: …"), as every rank reports its own errors.
    void runAsRank(int rank, int ranks);

    /// Said after "PROGRAM: stopped by SIGINT" when the body throws Interrupted.
    void setStopNote(std::string note) { stopNote_ = std::move(note); }

    /// Parses the command line (--help and --version exit 0 here, a bad command line 2), then
    /// runs `body` under runWithExitCodes and returns the exit code. A program that an MPI
    /// launcher started as one of several processes stops before the body, with exit 2
    /// (launcher_processes.h), unless it runs as their rank (runAsRank).
    int run(int argc, char** argv, const std::function<int()>& body);

  private:
    void limitThreads();

    std::string program_;
    std::string speaker_;  ///< program_, or "program (rank r of P)" for the ranks but rank 0
    bool isRank_ = false;
    CLI::App& app_;
    std::string stopNote_;
    std::vector<CLI::Option*> threadsOptions_;
    int threads_ = 0;
    bool quiet_ = false;
    std::unique_ptr<tbb::global_control> threadLimit_;
};

}  // namespace sdfdem::cli
