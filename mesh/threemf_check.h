// A 3MF package checked before assimp reads it.
//
// A 3MF file is a zip package (ECMA-376 Open Packaging Conventions) whose _rels/.rels names its
// root 3D model. assimp 5.2 asserts, and so aborts the program, when that model is not in the
// package or when a zip entry is damaged (found by fuzzing; fuzz/upstream/). This check opens
// the package with minizip (as assimp does), reads every entry to its end so that zip's CRC
// check runs, and makes sure the root model the relationships name is there.
//
// Example:
//   checkThreeMfFile("part.3mf");   // InputError: "part.3mf: the root model '3D/x.model' ..."
#pragma once

#include <filesystem>

namespace sdfdem {

/// Throws InputError for a .3mf file (by name) that is not a zip, has a damaged entry, has no
/// _rels/.rels, or whose root model is not in the package. Does nothing for other files.
void checkThreeMfFile(const std::filesystem::path& path);

}  // namespace sdfdem
