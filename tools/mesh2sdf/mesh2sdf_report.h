// The JSON report of a mesh2sdf run (--report; docs/mesh2sdf.md lists its keys): the input and
// its CAD tessellation, the diagnosis, self-intersections, the sign method and why, the grid,
// timings and warnings.
//
// Example:
//   result.report = mesh2sdfReport(options, imported, contract, prep.flippedInverted,
//                                  selfIntersections, sign, gridName, maxChordErrorM, result);
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "mesh/mesh_import.h"
#include "mesh/self_intersections.h"
#include "sdfgrid/grid_contract.h"
#include "tools/mesh2sdf/mesh2sdf_job.h"
#include "tools/mesh2sdf/sign_choice.h"

namespace sdfdem {

/// The pairs found and where (metres): the report's "self_intersections".
nlohmann::json selfIntersectionsJson(const SelfIntersectionReport& report);

/// @param selfIntersections  selfIntersectionsJson, or null when not looked for
/// @param maxChordErrorM     STEP/IGES: the chord error allowed (metres)
/// @param result             the run's result so far: lengths, band statistics, memory
///                           estimate, seconds, warnings
nlohmann::json mesh2sdfReport(const Mesh2SdfOptions& options, const ImportedMesh& imported,
                              const GridContract& contract, bool flippedInverted,
                              const nlohmann::json& selfIntersections, const SignChoice& sign,
                              const std::string& gridName, double maxChordErrorM,
                              const Mesh2SdfResult& result);

}  // namespace sdfdem
