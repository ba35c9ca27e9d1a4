// Import through assimp: formats, node transforms, units, mesh selection, bad files.
#include "mesh/mesh_import.h"

#include <assimp/material.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <assimp/Exporter.hpp>
#include <cstdint>
#include <fstream>

#include "core/error.h"
#include "mesh/gltf_check.h"
#include "mesh/mesh_diagnosis.h"
#include "test_meshes.h"

namespace sdfdem {
namespace {

using Eigen::Vector3d;

// A scene with one box mesh under a node translated by (10, 20, 30), for assimp's exporters.
std::unique_ptr<aiScene> boxScene(const TriangleMesh& box) {
    auto scene = std::make_unique<aiScene>();
    scene->mRootNode = new aiNode("root");
    auto* child = new aiNode("part");
    child->mTransformation = aiMatrix4x4(1, 0, 0, 10, 0, 1, 0, 20, 0, 0, 1, 30, 0, 0, 0, 1);
    child->mParent = scene->mRootNode;
    scene->mRootNode->addChildren(1, &child);
    child->mNumMeshes = 1;
    child->mMeshes = new unsigned[1]{0};
    scene->mNumMaterials = 1;
    scene->mMaterials = new aiMaterial* [1] { new aiMaterial() };
    scene->mNumMeshes = 1;
    scene->mMeshes = new aiMesh* [1] { new aiMesh() };
    aiMesh* mesh = scene->mMeshes[0];
    mesh->mName = "box";
    mesh->mMaterialIndex = 0;
    mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    mesh->mNumVertices = static_cast<unsigned>(box.vertices.size());
    mesh->mVertices = new aiVector3D[mesh->mNumVertices];
    for (unsigned i = 0; i < mesh->mNumVertices; ++i)
        mesh->mVertices[i] = aiVector3D(static_cast<float>(box.vertices[i].x()),
                                        static_cast<float>(box.vertices[i].y()),
                                        static_cast<float>(box.vertices[i].z()));
    mesh->mNumFaces = static_cast<unsigned>(box.triangles.size());
    mesh->mFaces = new aiFace[mesh->mNumFaces];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
        mesh->mFaces[f].mNumIndices = 3;
        mesh->mFaces[f].mIndices =
            new unsigned[3]{box.triangles[f][0], box.triangles[f][1], box.triangles[f][2]};
    }
    return scene;
}

class MeshImportFormats : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(MeshImportFormats, ReadsTheBoxWithItsNodeTransform) {
    const auto [exporter, extension] = GetParam();
    const auto dir = test::freshDirectory("import_" + exporter);
    const TriangleMesh box = test::makeBox(Vector3d(0, 0, 0), Vector3d(4, 2, 1));
    auto scene = boxScene(box);
    Assimp::Exporter out;
    const auto path = dir / ("box." + extension);
    ASSERT_EQ(out.Export(scene.get(), exporter, path.string()), AI_SUCCESS) << out.GetErrorString();

    MeshImportOptions options;
    options.unit = "mm";
    const ImportedMesh in = importMesh(path, options);
    EXPECT_EQ(in.mesh.triangles.size(), 12u);
    EXPECT_EQ(in.mesh.vertices.size(), 8u) << "corners must be welded into 8 vertices";
    const MeshDiagnosis d = diagnoseMesh(in.mesh);
    EXPECT_TRUE(d.watertight());
    EXPECT_NEAR(d.signedVolume, 8e-9, 1e-15);  // 4 × 2 × 1 mm³ in m³, outward
    // The node's translation, in metres. assimp 5.2's 3MF exporter writes no build transform,
    // so that file holds the box where the mesh has it.
    const Vector3d shift = exporter == "3mf" ? Vector3d(0, 0, 0) : Vector3d(0.010, 0.020, 0.030);
    EXPECT_NEAR(d.bbox.min.x(), shift.x(), 1e-9);
    EXPECT_NEAR(d.bbox.min.y(), shift.y(), 1e-9);
    EXPECT_NEAR(d.bbox.max.z(), shift.z() + 0.001, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Assimp, MeshImportFormats,
                         ::testing::Values(std::pair{"stl", "stl"}, std::pair{"stlb", "stl"},
                                           std::pair{"obj", "obj"}, std::pair{"ply", "ply"},
                                           std::pair{"plyb", "ply"}, std::pair{"gltf2", "gltf"},
                                           std::pair{"glb2", "glb"}, std::pair{"3mf", "3mf"},
                                           std::pair{"collada", "dae"}),
                         [](const auto& param) { return param.param.first; });

TEST(MeshImport, ReadsOffAndAppliesTheUnit) {
    const auto dir = test::freshDirectory("import_off");
    std::ofstream(dir / "tet.off") << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    for (const auto& [unit, scale] : {std::pair{"mm", 1e-3}, std::pair{"cm", 1e-2},
                                      std::pair{"m", 1.0}, std::pair{"in", 0.0254}}) {
        MeshImportOptions o;
        o.unit = unit;
        const ImportedMesh in = importMesh(dir / "tet.off", o);
        ASSERT_EQ(in.mesh.triangles.size(), 4u);
        const MeshDiagnosis d = diagnoseMesh(in.mesh);
        EXPECT_TRUE(d.watertight());
        EXPECT_NEAR(d.signedVolume, scale * scale * scale / 6.0, 1e-12 * scale * scale * scale);
        EXPECT_DOUBLE_EQ(d.bbox.max.x(), scale);
    }
}

TEST(MeshImport, MergesMeshesOrPicksOneByName) {
    const auto dir = test::freshDirectory("import_names");
    std::ofstream(dir / "two.obj")
        << "o first\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
           "o second\nv 5 0 0\nv 6 0 0\nv 5 1 0\nv 5 0 1\nf 4 5 6\nf 4 6 7\n";
    MeshImportOptions all;
    EXPECT_EQ(importMesh(dir / "two.obj", all).mesh.triangles.size(), 3u);
    MeshImportOptions one;
    one.meshName = "second";
    EXPECT_EQ(importMesh(dir / "two.obj", one).mesh.triangles.size(), 2u);
    one.meshName = "third";
    try {
        importMesh(dir / "two.obj", one);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("'third'"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("second"), std::string::npos) << e.what();
    }
}

TEST(MeshImport, GltfDefaultsToMetres) {
    const auto dir = test::freshDirectory("import_gltf_unit");
    const TriangleMesh box = test::makeBox(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
    auto scene = boxScene(box);
    Assimp::Exporter out;
    ASSERT_EQ(out.Export(scene.get(), "glb2", (dir / "b.glb").string()), AI_SUCCESS);
    const ImportedMesh in = importMesh(dir / "b.glb", {});
    EXPECT_EQ(in.unit, "m");
    EXPECT_FALSE(in.notes.empty());
    EXPECT_NEAR(diagnoseMesh(in.mesh).bbox.min.x(), 10.0, 1e-9);
}

/// The message of the error importing `path` throws; its exit code must be `code` (2: the file
/// cannot be read as a mesh, 1: it was read, but what it holds is unusable).
std::string importError(const std::filesystem::path& path, int code) {
    try {
        importMesh(path, {});
    } catch (const InputError& e) {
        EXPECT_EQ(e.exitCode(), code) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error for " << path;
    return {};
}

TEST(MeshImport, BadFilesNameTheProblem) {
    const auto dir = test::freshDirectory("import_bad");
    EXPECT_NE(importError(dir / "missing.stl", 2).find("no such file"), std::string::npos);
    std::ofstream(dir / "empty.stl").close();
    EXPECT_NE(importError(dir / "empty.stl", 2).find("empty"), std::string::npos);
    {
        std::ofstream noise(dir / "noise.stl", std::ios::binary);
        std::uint32_t x = 12345;
        for (int i = 0; i < 4096; ++i) {
            x = x * 1664525u + 1013904223u;
            noise.put(static_cast<char>(x >> 24));
        }
    }
    EXPECT_NE(importError(dir / "noise.stl", 2).find("could not be read"), std::string::npos);
    std::ofstream(dir / "nan.obj") << "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n";
    const std::string nan = importError(dir / "nan.obj", 1);
    EXPECT_NE(nan.find("non-finite"), std::string::npos) << nan;
    EXPECT_NE(nan.find("vertex 3"), std::string::npos) << nan;
    std::ofstream(dir / "points.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    const std::string points = importError(dir / "points.obj", 1);
    EXPECT_NE(points.find("no faces"), std::string::npos) << points;
}

// The tetrahedron of ReadsOffAndAppliesTheUnit as an ASCII PLY whose header says `vertices`.
std::string tetPly(int vertices) {
    return "ply\nformat ascii 1.0\ncomment a tetrahedron\nelement vertex " +
           std::to_string(vertices) +
           "\nproperty float x\nproperty float y\nproperty float z\nelement face 4\n"
           "property list uchar int vertex_indices\nend_header\n"
           "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
}

// assimp reads what a PLY header's counts say: one vertex too many and the first face line
// becomes a vertex, every face shifts. The lines are checked against the header first.
TEST(MeshImport, AnAsciiPlyWhoseHeaderLiesIsRefusedAtTheLine) {
    const auto dir = test::freshDirectory("import_ply_header");
    std::ofstream(dir / "tet.ply") << tetPly(4);
    const ImportedMesh in = importMesh(dir / "tet.ply", {});
    EXPECT_EQ(in.mesh.triangles.size(), 4u);
    EXPECT_TRUE(diagnoseMesh(in.mesh).watertight());

    std::ofstream(dir / "more.ply") << tetPly(5);  // line 15 is "3 0 2 1", read as vertex 5
    const std::string more = importError(dir / "more.ply", 1);
    EXPECT_NE(more.find("more.ply:15: vertex 5 of 5 has 4 numbers"), std::string::npos) << more;

    std::ofstream(dir / "fewer.ply") << tetPly(3);  // line 14 "0 0 1" read as a face
    const std::string fewer = importError(dir / "fewer.ply", 1);
    EXPECT_NE(fewer.find("fewer.ply:14: face 1 of 4 has 3 numbers"), std::string::npos) << fewer;

    std::ofstream(dir / "short.ply") << tetPly(4).substr(0, tetPly(4).size() - 8);
    const std::string cut = importError(dir / "short.ply", 1);
    EXPECT_NE(cut.find("declares 4 face elements, but the file ends after 3"), std::string::npos)
        << cut;

    std::ofstream(dir / "extra.ply") << tetPly(4) << "3 0 1 2\n";
    const std::string extra = importError(dir / "extra.ply", 1);
    EXPECT_NE(extra.find("extra.ply:19: data after the last element"), std::string::npos) << extra;
}

// The tetrahedron of ReadsOffAndAppliesTheUnit, with `header` for its counts line (line 2).
std::string tetOff(const std::string& header = "4 4 0") {
    return "OFF\n" + header + "\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
}

// assimp's OFF reader trusts the counts: too many and it allocates and constructs that many
// faces (minutes for a 48-byte file), one too many and a face line becomes a vertex; a face of
// more than 9 corners or an index past the last vertex it drops or clamps with a log line.
TEST(MeshImport, AnOffWhoseHeaderLiesIsRefusedAtTheLine) {
    const auto dir = test::freshDirectory("import_off_header");
    std::ofstream(dir / "tet.off") << tetOff();
    EXPECT_TRUE(diagnoseMesh(importMesh(dir / "tet.off", {}).mesh).watertight());
    std::ofstream(dir / "same_line.off") << "# a comment\nOFF 4 4 0\n" << tetOff().substr(10);
    EXPECT_EQ(importMesh(dir / "same_line.off", {}).mesh.triangles.size(), 4u);

    const auto refused = [&](const std::string& name, const std::string& text) {
        std::ofstream(dir / name, std::ios::binary) << text;
        return importError(dir / name, 1);
    };
    const std::string huge = refused("huge.off", tetOff("4444444444444400 4 0"));
    EXPECT_NE(huge.find("huge.off:2: the header declares more vertices than a 32-bit count"),
              std::string::npos)
        << huge;
    const std::string far = refused("far.off", tetOff("4 400000000 0"));
    EXPECT_NE(far.find("far.off:2: the header declares 4 vertices and 400000000 faces, "
                       "400000004 lines, but 8 follow it"),
              std::string::npos)
        << far;
    const std::string more = refused("more.off", tetOff("5 3 0"));  // line 7 "3 0 2 1"
    EXPECT_NE(more.find("more.off:7: vertex 5 of 5 has 4 numbers where 3 belong"),
              std::string::npos)
        << more;
    const std::string fewer = refused("fewer.off", tetOff("3 4 0"));  // line 6 "0 0 1"
    EXPECT_NE(fewer.find("fewer.off:6: face 1 of 4 does not begin"), std::string::npos) << fewer;
    const std::string extra = refused("extra.off", tetOff() + "3 0 1 2\n");
    EXPECT_NE(extra.find("extra.off:11: data after the last face"), std::string::npos) << extra;
    const std::string noEdges = refused("no_edges.off", tetOff("4 4"));
    EXPECT_NE(noEdges.find("no_edges.off:3: vertex 1 of 4 has 2 numbers where 3 belong"),
              std::string::npos)
        << noEdges;

    std::string big = tetOff();
    big.replace(big.find("3 0 2 1"), 7, "10 0 2 1 0 2 1 0 2 1 0");
    EXPECT_NE(refused("big_face.off", big).find("big_face.off:7: face 1 of 4 has 10 corners"),
              std::string::npos);
    std::string beyond = tetOff();
    beyond.replace(beyond.find("3 1 2 3"), 7, "3 1 2 4");
    EXPECT_NE(refused("beyond.off", beyond).find("beyond.off:10: face 4 of 4 refers to vertex 4"),
              std::string::npos);
    std::string nul = tetOff();
    nul[nul.find("1 0 0")] = '\0';
    EXPECT_NE(refused("nul.off", nul).find("nul.off:4: a NUL byte"), std::string::npos);
}

// The tetrahedron as a binary little-endian PLY whose header says `vertices`, with `extra`
// bytes after its data.
std::string binaryTetPly(int vertices, int extra = 0) {
    std::string text = "ply\nformat binary_little_endian 1.0\nelement vertex " +
                       std::to_string(vertices) +
                       "\nproperty float x\nproperty float y\nproperty float z\nelement face 4\n"
                       "property list uchar int vertex_indices\nend_header\n";
    const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    text.append(reinterpret_cast<const char*>(v), sizeof v);
    const std::int32_t f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (const auto& face : f) {
        text.push_back(3);
        text.append(reinterpret_cast<const char*>(face), sizeof face);
    }
    text.append(static_cast<std::size_t>(extra), '\0');
    return text;
}

// A binary PLY shorter or longer than its header says, or a header that is not PLY's, crashed
// assimp or was misread; each is refused before assimp sees it.
TEST(MeshImport, ABinaryPlyThatDisagreesWithItsHeaderIsRefused) {
    const auto dir = test::freshDirectory("import_ply_binary");
    std::ofstream(dir / "tet.ply", std::ios::binary) << binaryTetPly(4);
    EXPECT_TRUE(diagnoseMesh(importMesh(dir / "tet.ply", {}).mesh).watertight());

    // One vertex too many: the 5th is read from face 1's bytes, and "face 1" begins with the
    // last byte of the real one's indices, 0.
    std::ofstream(dir / "more.ply", std::ios::binary) << binaryTetPly(5);
    const std::string more = importError(dir / "more.ply", 1);
    EXPECT_NE(more.find("more.ply (byte 229): face 1 has no vertices"), std::string::npos) << more;
    std::ofstream(dir / "short.ply", std::ios::binary) << binaryTetPly(4).substr(0, 260);
    const std::string cut = importError(dir / "short.ply", 1);
    EXPECT_NE(cut.find("short.ply (byte 260): the header declares 4 face elements, but the "
                       "file ends in number 4"),
              std::string::npos)
        << cut;
    std::string far = binaryTetPly(4);
    far[far.size() - 4] = 9;  // the last face's last index: vertex 9 of 4
    std::ofstream(dir / "far.ply", std::ios::binary) << far;
    const std::string beyond = importError(dir / "far.ply", 1);
    EXPECT_NE(beyond.find("face 4 names vertex 9, but the header declares 4 vertices (0 to 3)"),
              std::string::npos)
        << beyond;
    std::ofstream(dir / "extra.ply", std::ios::binary) << binaryTetPly(4, 7);
    const std::string extra = importError(dir / "extra.ply", 1);
    EXPECT_NE(extra.find("7 bytes after the last element"), std::string::npos) << extra;

    std::ofstream(dir / "garbled.ply", std::ios::binary) << "format ascii 1.0\n" << tetPly(4);
    const std::string garbled = importError(dir / "garbled.ply", 1);
    EXPECT_NE(garbled.find("garbled.ply:1: a PLY file begins with the line 'ply'"),
              std::string::npos)
        << garbled;
    std::string badType = binaryTetPly(4);
    badType.replace(badType.find("float y"), 7, "flaot y");
    std::ofstream(dir / "type.ply", std::ios::binary) << badType;
    const std::string type = importError(dir / "type.ply", 1);
    EXPECT_NE(type.find("type.ply:5: 'property flaot y': unknown property type"), std::string::npos)
        << type;
}

// A triangle as glTF 2.0: one buffer (3 float positions), one view, one accessor, one mesh.
std::string triangleGltf(const std::string& attributes, int count) {
    return R"({"asset": {"version": "2.0"}, "meshes": [{"primitives": [{"attributes": )" +
           attributes +
           R"(}]}], "accessors": [{"bufferView": 0, "componentType": 5126, "count": )" +
           std::to_string(count) +
           R"(, "type": "VEC3"}], "bufferViews": [{"buffer": 0, "byteLength": 36}], "buffers": )"
           R"([{"byteLength": 36, "uri": "data:application/octet-stream;base64,)"
           R"(AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]})";
}

// assimp's glTF 2 importer dereferences a null pointer for a primitive without positions and
// allocates an accessor's count whatever its buffer holds; such files are refused first.
TEST(MeshImport, AGltfWhoseReferencesDoNotFitIsRefused) {
    const auto dir = test::freshDirectory("import_gltf_refs");
    std::ofstream(dir / "ok.gltf") << triangleGltf(R"({"POSITION": 0})", 3);
    EXPECT_NO_THROW(checkGltfFile(dir / "ok.gltf"));
    std::ofstream(dir / "nopos.gltf") << triangleGltf(R"({"NORMAL": 0})", 3);
    const std::string nopos = importError(dir / "nopos.gltf", 1);
    EXPECT_NE(nopos.find("meshes[0].primitives[0] has no attributes.POSITION"), std::string::npos)
        << nopos;
    std::ofstream(dir / "past.gltf") << triangleGltf(R"({"POSITION": 1})", 3);
    const std::string past = importError(dir / "past.gltf", 1);
    EXPECT_NE(past.find("attributes.POSITION must be the index of one of the 1 accessors"),
              std::string::npos)
        << past;
    std::ofstream(dir / "count.gltf") << triangleGltf(R"({"POSITION": 0})", 1000000000);
    const std::string count = importError(dir / "count.gltf", 1);
    EXPECT_NE(count.find("accessors[0] holds 1000000000 elements of 12 bytes, more than its "
                         "buffer view's 36 bytes"),
              std::string::npos)
        << count;
    std::ofstream(dir / "broken.gltf") << triangleGltf(R"({"POSITION": 0})", 3).substr(0, 80);
    EXPECT_NE(importError(dir / "broken.gltf", 1).find("its JSON does not parse"),
              std::string::npos);
}

// assimp asserts (and so aborts) on a 3MF whose zip entries are damaged or whose
// relationships name a model the package lacks; such packages are refused first. The inputs
// are the fuzzer's, kept in its seed corpus.
TEST(MeshImport, ADamagedThreeMfPackageIsRefused) {
    const std::filesystem::path corpus =
        std::filesystem::path(SDFDEM_SOURCE_DIR) / "fuzz" / "corpus" / "mesh_3mf";
    EXPECT_EQ(importMesh(corpus / "cube.3mf", {}).mesh.triangles.size(), 12u);
    const std::string missing = importError(corpus / "rels_name_a_missing_model.3mf", 1);
    EXPECT_NE(missing.find("the 3D model '3D/missing.model' that _rels/.rels names is not in the "
                           "package"),
              std::string::npos)
        << missing;
    const std::string damaged = importError(corpus / "assimp_assert_2.3mf", 1);
    EXPECT_NE(damaged.find("zip entry '_rels/.rels' is damaged"), std::string::npos) << damaged;
    // A deflate stream that ends a byte early: minizip then skips its CRC check.
    const std::string early = importError(corpus / "model_stream_ends_early.3mf", 1);
    EXPECT_NE(early.find("zip entry '3D/3dmodel.model' is damaged: it decompresses to 950 bytes, "
                         "its header says 951"),
              std::string::npos)
        << early;
}

// The root model is found as assimp finds it; each way of not finding it is refused (assimp
// would abort on an empty name, an empty model or a name it rewrites).
TEST(MeshImport, AThreeMfPackageWhoseRootModelCannotBeFoundIsRefused) {
    const std::filesystem::path corpus =
        std::filesystem::path(SDFDEM_SOURCE_DIR) / "fuzz" / "corpus" / "mesh_3mf";
    const std::pair<const char*, const char*> cases[] = {
        {"rels_not_well_formed.3mf", "_rels/.rels is not well-formed XML (Start-end tags mismatch"},
        {"rels_names_no_start_part.3mf",
         "_rels/.rels names no 3D model (no Relationship of type "
         "http://schemas.microsoft.com/3dmanufacturing/2013/01/"
         "3dmodel)"},
        {"root_model_empty.3mf", "the 3D model '3D/3dmodel.model' is empty"},
        {"root_model_dot_segment.3mf",
         "_rels/.rels names the 3D model '3D/./3dmodel.model', which is not a valid part name"}};
    for (const auto& [file, message] : cases) {
        const std::string error = importError(corpus / file, 1);
        EXPECT_NE(error.find(message), std::string::npos) << file << ": " << error;
    }
}

}  // namespace
}  // namespace sdfdem
