// SHA-256 of a file's bytes (OpenSSL's libcrypto), as lowercase hex: the grid contract's
// sdf_source_sha256, so that a grid names exactly which mesh it was made from, and of byte
// strings, so that two solver states can be compared bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace sdfdem {

/// @return 64 hex digits of `length` of the file's bytes from `offset` on (all of them by
///         default); throws InputError if the file cannot be read.
std::string sha256OfFile(const std::filesystem::path& path, std::uint64_t offset = 0,
                         std::uint64_t length = UINT64_MAX);

/// @return 64 hex digits of the SHA-256 of `bytes` (e.g. a solver state, for determinism).
std::string sha256Hex(const std::string& bytes);
/// The same of `size` bytes at `data`.
std::string sha256Hex(const void* data, std::size_t size);

}  // namespace sdfdem
