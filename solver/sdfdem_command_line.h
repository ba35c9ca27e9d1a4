// sdfdem's command line: the `run` and `sweep` subcommands and their flags, declared on a
// CLI11 app, and the run or sweep they ask for. main.cpp and the command-line fuzz target
// (fuzz/) share it, so the flags a user types are the flags that are tested.
//
// Example:
//   CLI::App app{"sdfdem: ..."};
//   cli::ProgramFront front("sdfdem", app);
//   SdfdemCommandLine line;
//   declareSdfdemCommandLine(app, front, line);
//   return front.run(argc, argv, [&] {
//       if (line.isSweep()) { SweepOptions s = line.sweepOptions(); ... }
//       RunOptions r = line.runOptions(front); ...
//   });
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "cli/program_front.h"
#include "solver/diefill/sweep_job.h"
#include "solver/run/run_job.h"

namespace sdfdem {

/// What the command line said, before any of it is checked beyond its syntax.
struct SdfdemCommandLine {
    std::string scenario, output, restart, speeds, maxMemory;
    double endTime = 0.0, shoeSpeed = 0.0;  ///< used when their flag is given
    SweepOptions sweep;                     ///< --jobs
    CLI::App* sweepCommand = nullptr;
    CLI::Option* runEndTime = nullptr;
    CLI::Option* runShoeSpeed = nullptr;
    CLI::Option* sweepEndTime = nullptr;

    bool isSweep() const { return sweepCommand->parsed(); }
    /// `sdfdem run`: throws UsageError unless exactly one of a scenario and --restart is given.
    RunOptions runOptions(const cli::ProgramFront& front) const;
    /// `sdfdem sweep`: throws UsageError for a speed list that is not positive numbers.
    SweepOptions sweepOptions() const;
};

/// Declares `run` and `sweep` with their flags (and --threads, --quiet) on `app`, bound to
/// `line` (which must outlive the parse).
void declareSdfdemCommandLine(CLI::App& app, cli::ProgramFront& front, SdfdemCommandLine& line);

}  // namespace sdfdem
