#include "tools/mesh2sdf/mesh2sdf_settings.h"

#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include "core/error.h"
#include "core/output_paths.h"
#include "mesh/angle_spec.h"
#include "tools/mesh2sdf/memory_limit.h"

namespace sdfdem {

Mesh2SdfSettings checkMesh2SdfOptions(const Mesh2SdfOptions& o) {
    if (o.output.empty()) throw UsageError("no output file given", "add -o OUT.vdb");
    // The destinations first: a run that could not write its result computes nothing, and
    // no output may overwrite the mesh or the other output.
    OutputPaths paths;
    paths.addInput(o.input, "the input mesh");
    paths.addOutput(o.output, "-o");
    paths.addOutput(o.report, "--report");
    paths.check();
    if (o.sign != "auto" && o.sign != "pseudonormal" && o.sign != "winding")
        throw UsageError(fmt::format("--sign '{}' is not a sign method", o.sign),
                         "use auto, pseudonormal or winding");
    if (o.search != "leaf" && o.search != "tree")
        throw UsageError(fmt::format("--search '{}' is not a search method", o.search),
                         "use leaf or tree");
    if (!o.unit.empty()) unitToMetres(o.unit, "--unit");
    if (o.voxel != "auto") parseLength(o.voxel, "--voxel");
    parseLength(o.band, "--band");
    parseLength(o.interiorBand, "--interior-band");
    if (o.openingSearch != "0" && parseLength(o.openingSearch, "--opening-search").value < 0)
        throw UsageError(fmt::format("--opening-search '{}' is negative", o.openingSearch),
                         "give a width to measure openings up to (3mm, 32vox), or 0 for none");
    Mesh2SdfSettings s;
    s.deflection = parseLength(deflectionText(o), "--deflection");
    s.maxChordError = parseLength(o.maxChordError, "--max-chord-error");
    s.angularDeflectionRad = parseAngle(o.angularDeflection, "--angular-deflection");
    s.memoryLimit =
        o.maxMemory.empty() ? defaultMemoryLimit() : parseByteSize(o.maxMemory, "--max-memory");
    return s;
}

std::string deflectionText(const Mesh2SdfOptions& o) {
    return o.deflection.empty() ? std::string("0.1vox") : o.deflection;
}

double resolveVoxel(const Mesh2SdfOptions& o, const BoundingBox& box) {
    double voxel = 0;
    if (o.voxel == "auto") {
        voxel = box.extent().maxCoeff() / 200.0;
    } else {
        const LengthSpec v = parseLength(o.voxel, "--voxel");
        if (v.inVoxels)
            throw UsageError(
                fmt::format("--voxel '{}': the voxel size cannot be given in voxels", o.voxel),
                "give a length, e.g. --voxel 0.05mm");
        voxel = v.value;
    }
    if (!(voxel > 0) || !std::isfinite(voxel)) {
        throw UsageError(fmt::format("--voxel '{}': the voxel size must be positive", o.voxel),
                         "give a positive length, e.g. --voxel 0.05mm");
    }
    // OpenVDB refuses a linear transform whose determinant is below 3e-15 (ScaleMap), so
    // grids in metres cannot have voxels finer than about 14.4 µm.
    if (voxel * voxel * voxel < 3.0e-15) {
        throw UsageError(fmt::format("--voxel {:.4g} m is finer than the 14.4 µm OpenVDB can "
                                     "represent in a grid of metres",
                                     voxel),
                         "choose --voxel 0.015mm or coarser");
    }
    return voxel;
}

GridLengths resolveBands(const Mesh2SdfOptions& o, double voxel) {
    GridLengths r{};
    r.voxel = voxel;
    const LengthSpec ext = parseLength(o.band, "--band");
    const LengthSpec in = parseLength(o.interiorBand, "--interior-band");
    r.exterior = ext.resolve(r.voxel);
    r.interior = in.resolve(r.voxel);
    for (const auto& [spec, value, flag] :
         {std::tuple{ext, r.exterior, "--band"}, std::tuple{in, r.interior, "--interior-band"}}) {
        if (value < r.voxel * (1.0 - 1e-12)) {
            throw UsageError(
                fmt::format("{} '{}' is {:.4g} voxels, narrower than one voxel ({:.6g} m)", flag,
                            spec.text, value / r.voxel, r.voxel),
                fmt::format("a narrow band needs at least one voxel on each side; use {} 3vox",
                            flag));
        }
    }
    return r;
}

}  // namespace sdfdem
