// What `sdfdem sweep` tells the user at the end: the fill ratio at each shoe speed, the fitted
// critical-velocity law, and where the results are.
//
//   shoe speed (m/s)  fill ratio
//               0.05  0.9731
//                0.4  failed
//   critical velocity v_c = 0.1213 ± 0.0041 m/s, exponent n = 1.52 ± 0.09
//   results in out/sweep (sweep.csv)
#pragma once

#include <cstdio>

#include "solver/diefill/sweep_job.h"

namespace sdfdem {

/// Prints the table, the fit (or why there is none) and the output folder on `out`.
void printSweepReport(const SweepResult& result, std::FILE* out);

/// exit_code::kOk when every run of the sweep succeeded, kBadData when one failed.
int sweepExitCode(const SweepResult& result);

}  // namespace sdfdem
