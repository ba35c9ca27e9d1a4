// SHA-256 of a file's bytes (OpenSSL's libcrypto), as lowercase hex: the grid contract's
// sdf_source_sha256, so that a grid names exactly which mesh it was made from.
#pragma once

#include <filesystem>
#include <string>

namespace sdfdem {

/// @return 64 hex digits; throws InputError if the file cannot be read.
std::string sha256OfFile(const std::filesystem::path& path);

}  // namespace sdfdem
