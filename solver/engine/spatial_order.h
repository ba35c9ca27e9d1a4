// The order particles are kept in: blocks that are the leaves of a k-d tree, cells in Morton
// order inside each block.
//
// Why this order: the particles' slots are cut into blocks of kBlockSize for the force loops,
// and the blocks into one contiguous share per thread (block_scheduler.h). Both cuts should be
// compact regions of space: a block then has few pairs with other blocks, and a thread reads
// few particles another core has written. A Morton (Z-curve) order of cells alone makes
// compact blocks, but a cut at half the blocks falls inside one of its sub-cubes
// unless the packing fills a power-of-two box, and the two halves then interlock: on the
// benchmark lattice two threads spent 40–60 % more CPU time in the integration pass than one.
// Splitting the particles between blocks across the longest side, and each part again, puts a
// plane between the halves, planes between the quarters, and so on down to the blocks. Inside
// a block the Morton order keeps neighbours close in memory (a k-d order down to single
// particles was 7 % slower on one thread).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "solver/engine/vec3.h"

namespace sdfdem {

/// The permutation of slots that orders `positions` in groups of `group` consecutive places
/// that are the leaves of a k-d tree: a node of several groups is split across the longest
/// side of its bounding box between groups (half of its whole groups below, ties between equal
/// coordinates broken by slot), the lower part first. Inside a group, places follow the Morton
/// code of the particles' cells (cubes of side `cell` from the lowest corner of all), ties by
/// slot. A pure function of the positions and their slots, so runs with any thread count order
/// alike.
///
/// @param positions  one per slot
/// @param group      the size of the groups (the force loops' blocks), ≥ 1
/// @param cell       the side of the cells for the Morton order inside a group, m (> 0)
/// @return order     order[k] is the slot that goes to place k
///
/// Example:
///     particles.permute(kdTreeOrder(particles.position, kBlockSize, 2 * rMax + skin));
std::vector<std::uint32_t> kdTreeOrder(const std::vector<Vec3>& positions, std::size_t group,
                                       double cell);

}  // namespace sdfdem
