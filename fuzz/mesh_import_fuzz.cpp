// Fuzz target: a mesh file as a user brings it, through import, preparation and diagnosis.
// Built once per format (SDFDEM_FUZZ_EXTENSION: ".stl", ".obj", ".ply", ".off", ".gltf",
// ".glb", ".3mf", ".step", ".igs"), since the importer is chosen by the file's name and
// content. Debian's assimp and OpenCASCADE are not instrumented: the fuzzer sees no coverage
// inside them, so it explores their output more than their parsing (docs/reliability.md).
//
// A reader may refuse an input only with InputError (FileError, UsageError): that is the
// message a user sees. Anything else leaving importMesh or prepareMesh — another exception,
// a crash, a sanitizer report, a mesh with a non-finite vertex — is a finding.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "core/error.h"
#include "fuzz/fuzz_scratch.h"
#include "mesh/mesh_diagnosis.h"
#include "mesh/mesh_import.h"
#include "mesh/mesh_preparation.h"

#ifndef SDFDEM_FUZZ_EXTENSION
#error "build with -DSDFDEM_FUZZ_EXTENSION=\".stl\" (or another mesh format's extension)"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace sdfdem;
    const auto path =
        fuzz::writeScratchFile(std::string("input") + SDFDEM_FUZZ_EXTENSION, data, size);
    try {
        ImportedMesh in = importMesh(path, MeshImportOptions{});
        for (const auto& v : in.mesh.vertices)
            if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z()))
                std::abort();  // importMesh promises finite coordinates or an InputError
        for (const auto& t : in.mesh.triangles)
            for (int k = 0; k < 3; ++k)
                if (t[k] >= in.mesh.vertices.size()) std::abort();  // and indices in range
        prepareMesh(in.mesh, false, path.string());
        diagnoseMesh(in.mesh);
    } catch (const InputError&) {
        // refused with a message: what a reader should do with bad data
    }
    return 0;
}
