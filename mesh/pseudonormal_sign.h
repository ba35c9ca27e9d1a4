// The sign of the distance from angle-weighted pseudonormals (Bærentzen & Aanæs, "Signed
// distance computation using the angle weighted pseudonormal", IEEE TVCG 11(3), 2005).
//
// For a closed, manifold, consistently oriented mesh, a point p with closest point q on the
// mesh is outside exactly when (p − q) · N > 0, where N is the pseudonormal of the feature
// that holds q: the face normal on a face, the sum of the two face normals on an edge, and on
// a vertex the sum of the incident face normals each weighted by the face's angle at the
// vertex. Those are the only normals for which the theorem holds at edges and vertices.
#pragma once

#include <array>
#include <vector>

#include "mesh/mesh_distance.h"

namespace sdfdem {

class PseudonormalSign {
  public:
    /// @param mesh  watertight (MeshDiagnosis::watertight()), outward oriented
    explicit PseudonormalSign(const TriangleMesh& mesh);

    /// +1 outside (free space), −1 inside solid, 0 on the surface.
    /// @param p        the query point
    /// @param nearest  its nearest point on the mesh, as MeshDistance returns it
    double sign(const Eigen::Vector3d& p, const MeshNearest& nearest) const;

    /// The pseudonormal of the closest feature (not normalised).
    const Eigen::Vector3d& pseudonormal(const MeshNearest& nearest) const;

  private:
    std::vector<Eigen::Vector3d> faceNormals_;                 ///< unit
    std::vector<std::array<Eigen::Vector3d, 3>> edgeNormals_;  ///< per face: AB, BC, CA
    std::vector<Eigen::Vector3d> vertexNormals_;               ///< angle weighted
    const TriangleMesh& mesh_;
};

}  // namespace sdfdem
