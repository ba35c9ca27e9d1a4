// A 3MF package checked before assimp reads it.
//
// A 3MF file is a zip package (ECMA-376 Open Packaging Conventions) whose _rels/.rels names its
// root 3D model. assimp 5.2 asserts, and so aborts the program, when that model is not in the
// package or when a zip entry is damaged (found by fuzzing; fuzz/upstream/). This check opens
// the package with minizip and parses _rels/.rels with pugixml (the libraries assimp uses),
// reads every entry to its end so that zip's CRC and length checks run, and finds the root
// model as assimp does: it must be in the package, under a valid part name, and not empty.
//
// Example:
//   checkThreeMfFile("part.3mf");   // InputError: "part.3mf: the root model '3D/x.model' ..."
#pragma once

#include <filesystem>

namespace sdfdem {

/// Throws InputError for a .3mf file (by name) that is not a zip, has a damaged entry, has no
/// _rels/.rels or one that is not well-formed XML, or whose root model is not in the package
/// or is empty. Does nothing for other files.
void checkThreeMfFile(const std::filesystem::path& path);

}  // namespace sdfdem
