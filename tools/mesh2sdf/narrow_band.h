// The exact narrow-band signed distance grid of a mesh: the heart of mesh2sdf.
//
// 1. Topology. Blocks of 32³ voxels, then leaves of 8³, are kept when the distance from their
//    centre to the mesh, less their half-diagonal, is below the band: no voxel of a discarded
//    node can be within the band, so nothing is missed (one CGAL query per node).
// 2. Distances, in parallel over leaves (TBB). Every voxel of a kept leaf gets its exact
//    distance to the nearest triangle, in double precision, stored as float:
//      - NearestSearch::LeafCandidates (leaf_nearest.h): the triangles within d₀ + 2h of the leaf
//      centre
//        (d₀ its distance, h the leaf's half-diagonal) contain every voxel's nearest triangle;
//        they are gathered once per leaf, sorted by distance to the centre, and each voxel scans
//        them until the sorted lower bound d(c, t) − |p − c| exceeds its best distance. The
//        scan starts from the previous voxel's triangle (a seeded upper bound).
//      - NearestSearch::SeededTree: a CGAL AABB query per voxel seeded with the previous
//        voxel's nearest triangle.
//    The sign comes from pseudonormals (watertight meshes) or the winding number (others).
//    Voxels inside (−interior, +exterior) are active; the others in the leaf are inactive and
//    carry +exterior or −interior by their exact sign.
// 3. Tiles between leaves get ±band by OpenVDB's signed flood fill (tools::signedFloodFill
//    WithValues), so the sign is right everywhere in the grid's bounding box.
//
// The result does not depend on the thread count: each leaf is computed alone, in a fixed
// voxel order, and leaves are inserted in a fixed order.
#pragma once

#include <cstddef>
#include <string>

#include <openvdb/openvdb.h>

#include "core/progress.h"
#include "mesh/mesh_diagnosis.h"
#include "mesh/mesh_distance.h"

namespace sdfdem {

class PseudonormalSign;
class WindingNumber;

enum class NearestSearch { LeafCandidates, SeededTree };

struct NarrowBandOptions {
    double voxelM = 0.0;
    double exteriorBandM = 0.0;  ///< active band outside the solid
    double interiorBandM = 0.0;  ///< active band inside the solid
    NearestSearch search = NearestSearch::LeafCandidates;
    std::string gridName = "sdf";
    /// Refuse (UsageError) when the candidate leaves would need more bytes than this; 0: no
    /// limit. The caller subtracts what the mesh and its search structures already hold.
    std::size_t maxLeafBytes = 0;
};

struct NarrowBandStats {
    std::size_t candidateLeaves = 0;
    std::size_t leaves = 0;
    std::size_t activeVoxels = 0;
    double topologySeconds = 0.0;
    double distanceSeconds = 0.0;
};

/// Exactly one of `pseudonormals` and `winding` is given: it decides the sign.
/// Throws Interrupted when `progress` reports an interrupt.
openvdb::FloatGrid::Ptr buildNarrowBand(const MeshDistance& distance,
                                        const PseudonormalSign* pseudonormals,
                                        const WindingNumber* winding,
                                        const NarrowBandOptions& options, Progress& progress,
                                        NarrowBandStats* stats = nullptr);

/// Bytes the run will need, estimated from the surface area before anything is allocated:
/// mesh, search tree, sign structures and grid leaves.
std::size_t estimateNarrowBandBytes(const MeshDiagnosis& diagnosis,
                                    const NarrowBandOptions& options, bool winding);

/// Bytes of grid leaves once the candidate leaves are known (an upper bound).
std::size_t leafBytes(std::size_t leaves);

}  // namespace sdfdem
