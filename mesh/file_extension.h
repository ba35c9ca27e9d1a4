// A file's extension in lower case, the way the mesh readers tell formats apart by name.
//
// Example:
//   lowerExtension("Die.STL");   // ".stl"
#pragma once

#include <filesystem>
#include <string>

namespace sdfdem {

/// The extension with its dot, lower case (ASCII); empty when there is none.
std::string lowerExtension(const std::filesystem::path& path);

}  // namespace sdfdem
