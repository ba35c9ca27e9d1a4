// The JSON report of an sdfcheck run (--report; schema sdfcheck-report/1 in docs/sdfcheck.md):
// the grid, the tolerances, the counts, every check with its details, the thin features, the
// comparison with the mesh, the pictures, the notes and the verdict.
//
// Example:
//   nlohmann::json r = sdfCheckReport(options, wall, findings);
#pragma once

#include <nlohmann/json.hpp>

#include "sdfgrid/grid_validation.h"
#include "tools/sdfcheck/sdfcheck_findings.h"
#include "tools/sdfcheck/sdfcheck_job.h"

namespace sdfdem {

nlohmann::json sdfCheckReport(const SdfCheckOptions& options, const WallGrid& wall,
                              const SdfCheckFindings& findings);

}  // namespace sdfdem
