// An OFF file's data against its header, before assimp reads it.
//
// An OFF file starts with "OFF" (or a variant: ST, C, N, 4, n prefixes), then the vertex,
// face and edge counts, then one line per vertex and one per face ("3 0 1 2"). assimp's OFF
// reader trusts the counts: a count beyond 32 bits wraps, a count larger than the file makes it
// allocate and construct that many faces (a 48-byte file kept it busy for minutes), a count one
// too large makes it read a face line as a vertex, and a face of more than 9 corners is
// dropped with only a log line. This check walks the lines as the header describes them and
// refuses the file at the first place that disagrees, or when lines are missing or left over.
//
// Example:
//   checkOffFile("part.off");   // InputError: "part.off:2: the header declares 9 vertices and
//                               //  6 faces, 15 lines, but 14 follow it"
#pragma once

#include <filesystem>

namespace sdfdem {

/// Throws InputError (the file and line, what the header declared, what is there) for a file
/// named .off or beginning with an OFF header whose counts or lines disagree. Does nothing for
/// other files.
void checkOffFile(const std::filesystem::path& path);

}  // namespace sdfdem
