#include "tools/mesh2sdf/sign_choice.h"

#include <fmt/format.h>

namespace sdfdem {

SignChoice chooseSign(const std::string& requested, const MeshDiagnosis& diagnosis) {
    SignChoice c;
    c.method = requested;
    if (c.method == "auto") {
        if (diagnosis.watertight()) {
            c.method = "pseudonormal";
            c.reason =
                "the mesh is closed, manifold, consistently oriented and has no "
                "degenerate faces";
        } else {
            c.method = "winding";
            c.reason = fmt::format(
                "the mesh is not watertight ({} boundary, {} non-manifold "
                "edges, {} degenerate faces)",
                diagnosis.boundaryEdges, diagnosis.nonManifoldEdges, diagnosis.degenerateFaces);
        }
        return c;
    }
    c.reason = "--sign " + c.method;
    if (c.method == "pseudonormal" && !diagnosis.watertight())
        c.warning =
            "--sign pseudonormal on a mesh that is not watertight: expect sign errors "
            "near its holes and defects (auto would choose winding)";
    return c;
}

}  // namespace sdfdem
