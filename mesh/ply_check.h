// A PLY file's data against its header, before assimp reads it.
//
// A PLY header declares each element's count and properties ("element vertex 8",
// "property float x", "property list uchar int vertex_indices"). assimp trusts it: in an ASCII
// file a header that declares one vertex too many makes it read the first face line as a
// vertex and every face after it from the wrong line, a garbage mesh without a word; a binary
// file shorter than its header says, or a header it cannot parse, crashes it. This check walks
// the data as the header describes it (the lines of an ASCII file, the bytes of a binary one)
// and refuses the file at the first place that disagrees, or when data is missing or left
// over. Turk, "The PLY polygon file format" (1994), is the format.
//
// Example:
//   checkPlyFile("part.ply");   // InputError: "part.ply:19: vertex 9 of 9 has 4 numbers ..."
#pragma once

#include <filesystem>

namespace sdfdem {

/// Throws InputError (the file and the line or byte, what the header declared, what is there)
/// for a file named .ply or beginning with "ply" whose header is malformed or does not match
/// its data. Does nothing for other files.
void checkPlyFile(const std::filesystem::path& path);

}  // namespace sdfdem
