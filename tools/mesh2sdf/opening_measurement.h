// The narrowest opening of a new grid's free space, measured once by mesh2sdf and recorded in
// the grid (sdf_narrowest_opening_m and its neighbours, docs/grid-contract.md), so that the
// solver can refuse parcels that cannot pass a die's narrowest feature without running
// sdfcheck. The measurement is sdfgrid/thin_features.h's: rays across the free space from
// every surface voxel, up to a search width. Walls and gaps thinner than 2 voxels, which the
// grid cannot resolve, come out of the same pass and are warned about.
//
// Example:
//   GridOpening o = measureOpening(grid, 3.2e-3, progress, warnings);
//   writeGridOpening(*grid, o);   // o.narrowestM = 2.42e-3 between two gear teeth
#pragma once

#include <string>
#include <vector>

#include <openvdb/openvdb.h>
#include <nlohmann/json.hpp>

#include "core/progress.h"
#include "sdfgrid/grid_contract.h"

namespace sdfdem {

/// @param searchM   free space is measured up to this width (> 0)
/// @param warnings  gets a line for thin walls and unresolved gaps, where the grid is too coarse
GridOpening measureOpening(const openvdb::FloatGrid::Ptr& grid, double searchM, Progress& progress,
                           std::vector<std::string>& warnings);

/// The report's "narrowest_opening": search_m, width_m and at_m (null when none is narrower).
nlohmann::json openingJson(const GridOpening& opening);

}  // namespace sdfdem
