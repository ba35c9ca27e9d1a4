// mesh2sdf's command line: its arguments and flags, declared on a CLI11 app and bound to a
// Mesh2SdfOptions. main.cpp and the command-line fuzz target (fuzz/) share it, so the flags
// a user types are the flags that are tested.
//
// Example:
//   CLI::App app{"mesh2sdf: ..."};
//   cli::ProgramFront front("mesh2sdf", app);
//   Mesh2SdfCommandLine line;
//   declareMesh2SdfCommandLine(app, front, line);
//   return front.run(argc, argv, [&] { Mesh2SdfOptions o = line.options(front); ... });
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "cli/program_front.h"
#include "tools/mesh2sdf/mesh2sdf_job.h"

namespace sdfdem {

/// What the command line said, before any of it is checked beyond its syntax.
struct Mesh2SdfCommandLine {
    Mesh2SdfOptions parsed;  ///< every flag but the paths below and --quiet
    std::string input, output, report;

    /// The run the command line asks for, --quiet taken from `front`.
    Mesh2SdfOptions options(const cli::ProgramFront& front) const;
};

/// Declares mesh2sdf's positional input, its flags, --threads and --quiet on `app`, bound to
/// `line` (which must outlive the parse).
void declareMesh2SdfCommandLine(CLI::App& app, cli::ProgramFront& front, Mesh2SdfCommandLine& line);

}  // namespace sdfdem
