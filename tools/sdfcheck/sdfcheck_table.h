// The table sdfcheck prints (stdout, unless --quiet): a line on the grid, the notes, the checks
// by section with verdict, measured value and limit, with a mesh the error by distance band
// and the worst voxels, the pictures written, and the overall PASS or FAIL.
//
// Example:
//   printSdfCheckTable(std::cout, "die.vdb", wall, findings);
#pragma once

#include <filesystem>
#include <iosfwd>

#include "sdfgrid/grid_validation.h"
#include "tools/sdfcheck/sdfcheck_findings.h"

namespace sdfdem {

void printSdfCheckTable(std::ostream& out, const std::filesystem::path& gridFile,
                        const WallGrid& wall, const SdfCheckFindings& findings);

}  // namespace sdfdem
