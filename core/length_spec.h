// Lengths as users type them on a command line: "1.5mm", "0.05 mm", "2e-4m", "4vox", "0.5in".
//
// A length is either absolute (converted to metres) or relative to the voxel size ("vox"),
// which is only known once the voxel size itself has been decided.
//
// Example:
//   LengthSpec band = parseLength("4vox", "--band");
//   double metres = band.resolve(voxelMetres);   // 4 * voxelMetres
#pragma once

#include <string>

namespace sdfdem {

/// Scale factor from a unit name (m, cm, mm, um, in) to metres; throws UsageError otherwise.
/// @param unit  the unit's name as the user typed it
/// @param what  the flag or key it came from, for the error message
double unitToMetres(const std::string& unit, const std::string& what);

struct LengthSpec {
    double value = 0.0;  ///< metres when !inVoxels, else a number of voxels
    bool inVoxels = false;
    std::string text;  ///< as the user wrote it, for messages

    /// The length in metres, given the voxel size in metres.
    double resolve(double voxelMetres) const { return inVoxels ? value * voxelMetres : value; }
};

/// Parses a length with a unit suffix. A bare number is taken in `defaultUnit` (which may be
/// "vox"). Throws UsageError naming `what` (e.g. "--band") on anything else.
LengthSpec parseLength(const std::string& text, const std::string& what,
                       const std::string& defaultUnit = "");

}  // namespace sdfdem
