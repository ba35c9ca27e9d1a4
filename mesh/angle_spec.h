// Angles as users type them on a command line: "20deg", "0.35rad", "20 deg".
//
// Example:
//   double a = parseAngle("20deg", "--angular-deflection");   // 0.349 (radians)
#pragma once

#include <string>

namespace sdfdem {

/// Radians from a number with the unit deg or rad. Throws UsageError naming `what` otherwise
/// (a bare number is refused: degrees and radians are both common).
double parseAngle(const std::string& text, const std::string& what);

}  // namespace sdfdem
