// A glTF file's references against each other (gltf_check.h).
#include "mesh/gltf_check.h"

#include <fmt/format.h>

#include <cctype>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "mesh/file_extension.h"

namespace sdfdem {

namespace {

using nlohmann::json;

[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& what) {
    throw InputError(fmt::format("{}: {}", path.string(), what),
                     "the glTF file does not describe a mesh that can be read: export it again");
}

// The JSON of a .glb: the first chunk after the 12-byte header, of type "JSON".
std::string glbJson(const std::string& bytes, const std::filesystem::path& path) {
    const auto u32 = [&](std::size_t at) {
        std::uint32_t v = 0;
        for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
        return v;
    };
    if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0)
        refuse(path, "not a binary glTF (.glb): it does not begin with 'glTF'");
    const std::uint32_t length = u32(12);
    if (u32(16) != 0x4E4F534Au || length > bytes.size() - 20)
        refuse(path, "the first chunk of a .glb must be its JSON, and fit in the file");
    return bytes.substr(20, length);
}

// The number of elements of json[key] (0 if absent or not an array).
std::size_t countOf(const json& j, const char* key) {
    return j.contains(key) && j[key].is_array() ? j[key].size() : 0;
}

// j[key] as an index below `limit`, or the refusal.
std::uint64_t indexIn(const json& j, const char* key, std::size_t limit, const std::string& where,
                      const char* what, const std::filesystem::path& path) {
    if (!j.contains(key) || !j[key].is_number_unsigned() || j[key].get<std::uint64_t>() >= limit)
        refuse(path,
               fmt::format("{}.{} must be the index of one of the {} {}", where, key, limit, what));
    return j[key].get<std::uint64_t>();
}

std::uint64_t unsignedOr(const json& j, const char* key, std::uint64_t fallback) {
    return j.contains(key) && j[key].is_number_unsigned() ? j[key].get<std::uint64_t>() : fallback;
}

// Bytes of one element of an accessor: components × component size (0 if unknown).
std::uint64_t elementBytes(const json& a) {
    const std::uint64_t type = unsignedOr(a, "componentType", 0);
    const std::uint64_t size = type == 5120 || type == 5121   ? 1
                               : type == 5122 || type == 5123 ? 2
                               : type == 5125 || type == 5126 ? 4
                                                              : 0;
    const std::string kind =
        a.contains("type") && a["type"].is_string() ? a["type"].get<std::string>() : "";
    const std::uint64_t n = kind == "SCALAR"                   ? 1
                            : kind == "VEC2"                   ? 2
                            : kind == "VEC3"                   ? 3
                            : kind == "VEC4" || kind == "MAT2" ? 4
                            : kind == "MAT3"                   ? 9
                            : kind == "MAT4"                   ? 16
                                                               : 0;
    return size * n;
}

void checkBuffers(const json& g, const std::filesystem::path& path) {
    const std::size_t buffers = countOf(g, "buffers");
    for (std::size_t v = 0; v < countOf(g, "bufferViews"); ++v) {
        const json& view = g["bufferViews"][v];
        const std::string where = fmt::format("bufferViews[{}]", v);
        const std::uint64_t b = indexIn(view, "buffer", buffers, where, "buffers", path);
        const std::uint64_t end =
            unsignedOr(view, "byteOffset", 0) + unsignedOr(view, "byteLength", 0);
        if (end > unsignedOr(g["buffers"][b], "byteLength", 0))
            refuse(path,
                   fmt::format("{} ends at byte {}, past the end of buffers[{}]", where, end, b));
    }
    for (std::size_t a = 0; a < countOf(g, "accessors"); ++a) {
        const json& acc = g["accessors"][a];
        if (!acc.contains("bufferView")) continue;  // all zeros by the specification
        const std::string where = fmt::format("accessors[{}]", a);
        const std::uint64_t v =
            indexIn(acc, "bufferView", countOf(g, "bufferViews"), where, "bufferViews", path);
        const std::uint64_t bytes = elementBytes(acc);
        if (bytes == 0) refuse(path, fmt::format("{} has no known componentType and type", where));
        const std::uint64_t count = unsignedOr(acc, "count", 0);
        const std::uint64_t length = unsignedOr(g["bufferViews"][v], "byteLength", 0);
        if (count > length / bytes)
            refuse(path,
                   fmt::format("{} holds {} elements of {} bytes, more than its buffer view's "
                               "{} bytes",
                               where, count, bytes, length));
    }
}

void checkMeshes(const json& g, const std::filesystem::path& path) {
    const std::size_t accessors = countOf(g, "accessors");
    for (std::size_t m = 0; m < countOf(g, "meshes"); ++m) {
        const json& mesh = g["meshes"][m];
        for (std::size_t p = 0; p < countOf(mesh, "primitives"); ++p) {
            const json& prim = mesh["primitives"][p];
            const std::string where = fmt::format("meshes[{}].primitives[{}]", m, p);
            if (!prim.contains("attributes") || !prim["attributes"].is_object() ||
                !prim["attributes"].contains("POSITION"))
                refuse(path, fmt::format("{} has no attributes.POSITION: a glTF mesh needs vertex "
                                         "positions",
                                         where));
            indexIn(prim["attributes"], "POSITION", accessors, where + ".attributes", "accessors",
                    path);
            if (prim.contains("indices"))
                indexIn(prim, "indices", accessors, where, "accessors", path);
        }
    }
}

// A .gltf or .glb by name, or by content as assimp recognises it: the binary magic "glTF", or a
// JSON object with an "asset" (every glTF has one).
enum class GltfKind { None, Json, Binary };

GltfKind gltfKind(const std::filesystem::path& path, const std::string& bytes) {
    const std::string ext = lowerExtension(path);
    if (ext == ".glb" || bytes.compare(0, 4, "glTF") == 0) return GltfKind::Binary;
    if (ext == ".gltf") return GltfKind::Json;
    const std::size_t first = bytes.find_first_not_of(" \t\r\n");
    if (first != std::string::npos && bytes[first] == '{' &&
        bytes.find("\"asset\"") != std::string::npos)
        return GltfKind::Json;
    return GltfKind::None;
}

}  // namespace

void checkGltfFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    const GltfKind kind = gltfKind(path, bytes);
    if (kind == GltfKind::None) return;
    const json g =
        json::parse(kind == GltfKind::Binary ? glbJson(bytes, path) : bytes, nullptr, false);
    if (g.is_discarded() || !g.is_object()) refuse(path, "its JSON does not parse");
    checkBuffers(g, path);
    checkMeshes(g, path);
}

}  // namespace sdfdem
