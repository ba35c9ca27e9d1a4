// Writes a Canvas as a PNG file, atomically: the picture appears complete at its path or not
// at all (core/atomic_file.h), so a viewer or a test never sees half a file.
//
// Example:
//   Canvas c(640, 480);
//   ... draw ...
//   writePng(c, "out/images/front_0.1s.png");   // InputError if it cannot be written
#pragma once

#include <filesystem>

#include "imaging/canvas.h"

namespace sdfdem {

/// @param canvas  the picture
/// @param path    the destination; its directory must exist (UsageError otherwise) and an
///                existing file there is replaced only once the new one is complete
void writePng(const Canvas& canvas, const std::filesystem::path& path);

}  // namespace sdfdem
