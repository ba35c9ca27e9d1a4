// The "mesh" section of sdfcheck, from a comparison of the grid with its mesh
// (mesh_comparison.h): the distance error against the tolerance, the sign errors, the angle
// of ∇φ against the exact direction (information), and the report's "mesh" object with the
// error statistics overall and by distance band, in voxels.
//
// Example:
//   MeshComparison c = compareWithMesh(wall, mesh, options, progress);
//   std::vector<CheckItem> items = meshCheckItems(c, wall.voxelM, tolerance);
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/sdfcheck/check_item.h"
#include "tools/sdfcheck/mesh_comparison.h"

namespace sdfdem {

/// @param voxel       metres; errors are shown in voxels
/// @param toleranceM  the largest |error| allowed
std::vector<CheckItem> meshCheckItems(const MeshComparison& comparison, double voxel,
                                      double toleranceM);

/// Statistics with every length × scale (1 / voxel: in voxels).
nlohmann::json errorStatsJson(const ErrorStats& stats, double scale);

/// The report's "mesh": the file and how it was read, what was compared, the statistics.
/// @param winding  the reference sign is the winding number (else pseudonormals)
/// @param sampled  a sample of the active voxels was compared, not all
nlohmann::json meshComparisonJson(const MeshComparison& comparison,
                                  const std::filesystem::path& mesh, const std::string& unit,
                                  bool winding, bool sampled, double voxel);

}  // namespace sdfdem
