#include "mesh/mesh_import.h"

#include <assimp/importerdesc.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <unordered_map>

#include <fmt/format.h>

#include "core/error.h"
#include "core/length_spec.h"
#include "mesh/cad_format.h"
#include "mesh/file_extension.h"
#include "mesh/gltf_check.h"
#include "mesh/off_check.h"
#include "mesh/ply_check.h"
#include "mesh/threemf_check.h"

namespace sdfdem {
namespace fs = std::filesystem;

namespace {

// Exact-coordinate welding key: two corners are the same vertex only if their transformed
// coordinates are bit-identical, as in an STL where each triangle repeats its corners.
struct CoordKey {
    double x, y, z;
    bool operator==(const CoordKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct CoordHash {
    std::size_t operator()(const CoordKey& k) const {
        const std::hash<double> h;
        std::size_t s = h(k.x);
        s ^= h(k.y) + 0x9e3779b97f4a7c15ULL + (s << 6) + (s >> 2);
        s ^= h(k.z) + 0x9e3779b97f4a7c15ULL + (s << 6) + (s >> 2);
        return s;
    }
};

struct SceneWalker {
    const aiScene* scene;
    const std::string& wanted;
    double scale;
    const fs::path& path;
    TriangleMesh mesh;
    std::unordered_map<CoordKey, std::uint32_t, CoordHash> weld;
    std::size_t sourceVertices = 0;
    std::size_t dropped = 0;
    bool matched = false;

    void walk(const aiNode* node, const aiMatrix4x4& parent) {
        const aiMatrix4x4 transform = parent * node->mTransformation;
        for (unsigned i = 0; i < node->mNumMeshes; ++i) {
            const aiMesh* m = scene->mMeshes[node->mMeshes[i]];
            const std::string name = m->mName.C_Str();
            if (!wanted.empty() && name != wanted && node->mName.C_Str() != wanted) continue;
            matched = true;
            add(m, transform);
        }
        for (unsigned c = 0; c < node->mNumChildren; ++c) walk(node->mChildren[c], transform);
    }

    void add(const aiMesh* m, const aiMatrix4x4& transform) {
        std::vector<std::uint32_t> local(m->mNumVertices);
        sourceVertices += m->mNumVertices;
        for (unsigned v = 0; v < m->mNumVertices; ++v) {
            const aiVector3D p = transform * m->mVertices[v];
            const CoordKey key{static_cast<double>(p.x) * scale, static_cast<double>(p.y) * scale,
                               static_cast<double>(p.z) * scale};
            if (!std::isfinite(key.x) || !std::isfinite(key.y) || !std::isfinite(key.z)) {
                throw InputError(
                    fmt::format("'{}': vertex {} of mesh '{}' has a non-finite coordinate "
                                "({}, {}, {})",
                                path.string(), v + 1, m->mName.C_Str(), m->mVertices[v].x,
                                m->mVertices[v].y, m->mVertices[v].z),
                    "repair the mesh in its CAD tool and export it again");
            }
            auto [it, inserted] =
                weld.try_emplace(key, static_cast<std::uint32_t>(mesh.vertices.size()));
            if (inserted) mesh.vertices.emplace_back(key.x, key.y, key.z);
            local[v] = it->second;
        }
        for (unsigned f = 0; f < m->mNumFaces; ++f) {
            const aiFace& face = m->mFaces[f];
            if (face.mNumIndices != 3) {  // points and lines after triangulation
                ++dropped;
                continue;
            }
            mesh.triangles.push_back(
                {local[face.mIndices[0]], local[face.mIndices[1]], local[face.mIndices[2]]});
        }
    }
};

// STEP and IGES go to OpenCASCADE; the result looks like any other imported mesh.
ImportedMesh importCadMesh(const fs::path& path, const CadSniff& sniff,
                           const MeshImportOptions& options) {
    const char* format = cadFormatName(sniff.format);
#ifdef SDFDEM_HAVE_OPENCASCADE
    if (!options.meshName.empty()) {
        throw UsageError(fmt::format("--mesh '{}': a {} file holds bodies, not meshes",
                                     options.meshName, format),
                         "choose a body with --solid N or --solid NAME, or omit it to merge all");
    }
    ImportedCad cad = importCad(path, sniff.format, options.unit, options.cad);
    ImportedMesh result;
    result.mesh = std::move(cad.mesh);
    result.format = format;
    result.unit = cad.unit;
    result.scaleToM = cad.scaleToM;
    for (const auto& b : cad.report.bodies) result.meshNames.push_back(b.name);
    result.sourceVertices = result.mesh.vertices.size();
    result.notes = std::move(cad.notes);
    result.warnings = std::move(cad.warnings);
    result.cad = std::move(cad.report);
    return result;
#else
    (void)options;
    throw UsageError(
        fmt::format("'{}' is {} {} file, and this build cannot read {}: it was built without "
                    "OpenCASCADE",
                    path.string(), sniff.format == CadFormat::Iges ? "an" : "a", format, format),
        "install OpenCASCADE (scripts/install-deps, or apt-get install libocct-data-exchange-dev "
        "libocct-modeling-algorithms-dev libocct-modeling-data-dev libocct-foundation-dev), "
        "then configure again with -DSDFDEM_WITH_OPENCASCADE=ON and rebuild; or tessellate the "
        "part in its CAD tool and give mesh2sdf an STL");
#endif
}

// A path that can hold a mesh: it exists, is a file, and is not empty.
void checkMeshFile(const fs::path& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) {
        throw FileError(fmt::format("'{}': no such file", path.string()),
                        "check the path of the mesh");
    }
    if (fs::is_directory(path, ec)) {
        throw FileError(fmt::format("'{}' is a directory, not a mesh file", path.string()));
    }
    if (fs::file_size(path, ec) == 0) {
        throw FileError(fmt::format("'{}' is empty (0 bytes)", path.string()),
                        "export the mesh again from its CAD tool");
    }
}

// A mesh file named like STEP or IGES (an IFC file named .step excepted) is refused, and so is
// --solid, which chooses a body of a CAD file.
void checkMeshFileIsNoCad(const fs::path& path, const CadSniff& sniff,
                          const MeshImportOptions& options) {
    if (sniff.extensionClaims != CadFormat::None && sniff.schema.rfind("IFC", 0) != 0) {
        const char* format = cadFormatName(sniff.extensionClaims);
        throw FileError(
            fmt::format("'{}' is named like a {} file but is not one: it does not begin {}",
                        path.string(), format,
                        sniff.extensionClaims == CadFormat::Step
                            ? "with ISO-10303-21; (the STEP exchange-file header)"
                            : "with an IGES start or global section record (column 73 S or G)"),
            fmt::format("export the part again as {}, or rename the file after its real format",
                        format));
    }
    if (!options.cad.solid.empty()) {
        throw UsageError(fmt::format("--solid '{}': '{}' is a mesh file, and --solid chooses a "
                                     "body of a STEP or IGES file",
                                     options.cad.solid, path.string()),
                         "use --mesh NAME to choose a mesh of a mesh file");
    }
}

// The unit the coordinates are read in: the one given, else metres for glTF (by its spec) and
// millimetres for the rest.
void chooseUnit(const std::string& ext, const MeshImportOptions& options, ImportedMesh& result) {
    result.unit = options.unit;
    if (result.unit.empty()) {
        const bool gltf = ext == ".gltf" || ext == ".glb";
        result.unit = gltf ? "m" : "mm";
        if (gltf)
            result.notes.push_back(
                "glTF coordinates are metres by the format's spec: "
                "--unit m assumed (give --unit to override)");
    }
    result.scaleToM = unitToMetres(result.unit, "--unit");
}

// The file's scene, triangulated; `importer` owns it.
const aiScene* readScene(Assimp::Importer& importer, const fs::path& path) {
    // Normals, texture coordinates and colours play no part in a distance field; removing them
    // keeps the importer from splitting vertices on their account.
    importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS,
                                aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                    aiComponent_COLORS | aiComponent_TEXCOORDS |
                                    aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
                                    aiComponent_TEXTURES | aiComponent_LIGHTS |
                                    aiComponent_CAMERAS | aiComponent_MATERIALS);
    const aiScene* scene =
        importer.ReadFile(path.string(), aiProcess_RemoveComponent | aiProcess_Triangulate |
                                             aiProcess_ValidateDataStructure);
    if (!scene || !scene->mRootNode) {
        const std::string why = importer.GetErrorString();
        const std::string what =
            fmt::format("'{}' could not be read as a mesh: {}", path.string(), why);
        // assimp's validation fails on what it did parse (a mesh without faces): bad data.
        if (why.rfind("Validation failed", 0) == 0)
            throw InputError(what, "repair the mesh in its CAD tool and export it again");
        throw FileError(what,
                        "mesh2sdf reads the formats assimp reads (STL, OBJ, PLY, OFF, glTF, "
                        "3MF, ...); check that the file is complete and of such a format");
    }
    return scene;
}

// assimp picks its reader by content as well as by extension; the format is named after the
// reader registered for the extension when there is one.
std::string formatName(const Assimp::Importer& importer, const std::string& ext) {
    std::string format;
    if (!ext.empty()) {
        const size_t index = importer.GetImporterIndex(ext.c_str());
        if (const aiImporterDesc* desc = importer.GetImporterInfo(index); desc)
            format = desc->mName;
    }
    if (format.empty()) format = ext.empty() ? "unknown" : ext.substr(1);
    return format;
}

// The scene's meshes (or the one named) merged and welded into result.mesh.
void mergeMeshes(const aiScene* scene, const fs::path& path, const MeshImportOptions& options,
                 ImportedMesh& result) {
    SceneWalker walker{scene, options.meshName, result.scaleToM, path, {}, {}, 0, 0, false};
    walker.walk(scene->mRootNode, aiMatrix4x4());
    if (!options.meshName.empty() && !walker.matched) {
        std::string names;
        for (const auto& n : result.meshNames) names += (names.empty() ? "'" : ", '") + n + "'";
        throw InputError(
            fmt::format("'{}' has no mesh named '{}'; its meshes are {}", path.string(),
                        options.meshName, names.empty() ? std::string("unnamed") : names),
            "choose one of those names with --mesh, or omit --mesh to merge all");
    }
    result.mesh = std::move(walker.mesh);
    result.sourceVertices = walker.sourceVertices;
    result.droppedPrimitives = walker.dropped;
    if (result.mesh.triangles.empty()) {
        throw InputError(
            fmt::format("'{}' has no faces, so no triangles ({} vertices{})", path.string(),
                        result.sourceVertices,
                        walker.dropped ? fmt::format(", {} points or lines", walker.dropped) : ""),
            "a signed distance needs a surface: export faces, not only points or curves");
    }
}

}  // namespace

ImportedMesh importMesh(const fs::path& path, const MeshImportOptions& options) {
    checkMeshFile(path);
    // By content first: a STEP file named .txt is still STEP, an STL named .step is not.
    const CadSniff sniff = sniffCadFormat(path);
    if (sniff.format != CadFormat::None) return importCadMesh(path, sniff, options);
    checkMeshFileIsNoCad(path, sniff, options);
    checkPlyFile(path);      // assimp trusts a PLY header
    checkOffFile(path);      // and an OFF header
    checkGltfFile(path);     // and a glTF's references
    checkThreeMfFile(path);  // and a 3MF package's root model

    ImportedMesh result;
    const std::string ext = lowerExtension(path);
    chooseUnit(ext, options, result);
    Assimp::Importer importer;
    const aiScene* scene = readScene(importer, path);
    result.format = formatName(importer, ext);
    for (unsigned i = 0; i < scene->mNumMeshes; ++i)
        result.meshNames.push_back(scene->mMeshes[i]->mName.C_Str());
    mergeMeshes(scene, path, options, result);
    return result;
}

}  // namespace sdfdem
