// Writes a Canvas as a PNG file, atomically: the picture appears complete at its path or not
// at all (core/atomic_file.h), so a viewer or a test never sees half a file.
//
// Example:
//   Canvas c(640, 480);
//   ... draw ...
//   writePng(c, "out/images/front_0.1s.png");   // FileError if it cannot be written
//
// The picture is encoded in memory and written by AtomicFile, so that a full disk is an error
// rather than a cut PNG.
#pragma once

#include <filesystem>
#include <string>

#include "core/atomic_file.h"
#include "imaging/canvas.h"

namespace sdfdem {

/// @param canvas  the picture
/// @param path    the destination; its directory must exist (UsageError otherwise) and an
///                existing file there is replaced only once the new one is complete
void writePng(const Canvas& canvas, const std::filesystem::path& path);

/// Writes the picture into `out`'s temporary file, for a caller that commits it with its other
/// outputs (AtomicFile::commitAll). Throws FileError if a write fails.
void writePng(const Canvas& canvas, AtomicFile& out);

/// The PNG file's bytes (RGB, 8 bits per channel).
std::string encodePng(const Canvas& canvas);

}  // namespace sdfdem
