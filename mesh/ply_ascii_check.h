// The data of an ASCII PLY file against its header, before assimp reads it.
//
// An ASCII PLY's header declares each element's count and properties ("element vertex 8",
// "property float x", "property list uchar int vertex_indices"), and each element instance is
// one line of numbers after "end_header". assimp trusts the counts: a header that declares one
// vertex too many makes it read the first face line as a vertex and every face after it from
// the wrong line, a garbage mesh without a word. This check walks the lines as the header
// describes them and refuses the file at the first line that disagrees, or when lines are
// missing or left over (Turk, "The PLY polygon file format", 1994, is the format).
//
// Example:
//   checkAsciiPly("part.ply");   // InputError: "part.ply:19: vertex 9 of 9 has 4 numbers ..."
#pragma once

#include <filesystem>

namespace sdfdem {

/// Throws InputError (file and line, what the header declared, what the line holds) when an
/// ASCII PLY's data does not match its header. Does nothing for a file that is not ASCII PLY
/// (binary PLY, another format): assimp's reader decides about those.
void checkAsciiPly(const std::filesystem::path& path);

}  // namespace sdfdem
