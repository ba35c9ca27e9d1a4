// A glTF 2.0 file's references checked before assimp reads it.
//
// assimp 5.2's glTF 2 importer trusts the file: a primitive without a POSITION attribute makes
// it dereference a null pointer (the program crashes), and an accessor whose count is larger
// than its buffer view makes it allocate that count (found by fuzzing; fuzz/upstream/). This
// check reads the JSON (of a .gltf, or the JSON chunk of a .glb) with nlohmann-json and refuses
// a file whose meshes, accessors and buffer views do not fit together, naming the object. The
// format is Khronos's glTF 2.0 specification (2021).
//
// Example:
//   checkGltfFile("part.gltf");   // InputError: "part.gltf: meshes[0].primitives[0] has no ..."
#pragma once

#include <filesystem>

namespace sdfdem {

/// Throws InputError for a .gltf or .glb file (by name) whose JSON does not parse, or whose
/// primitives, accessors or buffer views refer to what is not there or does not fit. Does
/// nothing for other files.
void checkGltfFile(const std::filesystem::path& path);

}  // namespace sdfdem
