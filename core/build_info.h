// Which build this program is: the version, the git commit of its sources and the solver's SIMD
// level, for --version and for every output to record (provenance: a result names the build
// that made it; a restart compares the checkpoint's build with its own).
//
// Example:
//   fmt::print("{}\n", versionLine("sdfdem"));   // "sdfdem 0.1.0 (commit 2ddfdea1b2c3)"
#pragma once

#include <string>

namespace sdfdem {

/// The project's version, "0.1.0".
const char* buildVersion();
/// The git commit of the sources at build time (12 hex digits), e.g. "2ddfdea1b2c3" or
/// "2ddfdea1b2c3-dirty" (files differed from that commit), or "unknown" (not built from git).
const char* buildCommit();
/// "PROGRAM VERSION (commit COMMIT)": what --version prints and outputs record as their maker.
std::string versionLine(const std::string& program);

}  // namespace sdfdem
