// sdfcheck's command line: its arguments and flags, declared on a CLI11 app and bound to an
// SdfCheckOptions. main.cpp and the command-line fuzz target (fuzz/) share it.
//
// Example:
//   CLI::App app{"sdfcheck: ..."};
//   cli::ProgramFront front("sdfcheck", app);
//   SdfCheckCommandLine line;
//   declareSdfCheckCommandLine(app, front, line);
//   return front.run(argc, argv, [&] { SdfCheckOptions o = line.options(front); ... });
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "cli/program_front.h"
#include "tools/sdfcheck/sdfcheck_job.h"

namespace sdfdem {

/// What the command line said, before any of it is checked beyond its syntax.
struct SdfCheckCommandLine {
    SdfCheckOptions parsed;  ///< every flag but the paths below and --quiet
    std::string grid, mesh, report, pngDir = ".";

    /// The check the command line asks for, --quiet taken from `front`.
    SdfCheckOptions options(const cli::ProgramFront& front) const;
};

/// Declares sdfcheck's positional grid, its flags, --threads and --quiet on `app`, bound to
/// `line` (which must outlive the parse).
void declareSdfCheckCommandLine(CLI::App& app, cli::ProgramFront& front, SdfCheckCommandLine& line);

}  // namespace sdfdem
