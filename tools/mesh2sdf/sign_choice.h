// Which sign a mesh2sdf grid gets, and why. Angle-weighted pseudonormals are exact and fast,
// but only on a watertight mesh; the generalized winding number copes with open and messy
// meshes. --sign auto chooses by the mesh's diagnosis; a method forced on a mesh it does not
// suit is kept, with a warning.
//
// Example:
//   SignChoice sign = chooseSign("auto", prep.diagnosis);
//   out << sign.method << ": " << sign.reason;   // winding: the mesh is not watertight (...)
#pragma once

#include <string>

#include "mesh/mesh_diagnosis.h"

namespace sdfdem {

struct SignChoice {
    std::string method;   ///< pseudonormal or winding
    std::string reason;   ///< why, for the summary and the report
    std::string warning;  ///< empty, or why the forced method may give wrong signs
};

/// @param requested  auto, pseudonormal or winding (as checked by checkMesh2SdfOptions)
SignChoice chooseSign(const std::string& requested, const MeshDiagnosis& diagnosis);

}  // namespace sdfdem
