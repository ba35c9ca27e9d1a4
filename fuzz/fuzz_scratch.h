// The scratch directory of a fuzz target: the readers under test take paths, so each input is
// written to a file there first. One directory per process (under $TMPDIR), removed at exit;
// a crash leaves it for the reproducer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace sdfdem::fuzz {

/// This process's scratch directory, created on first use.
const std::filesystem::path& scratchDirectory();

/// Writes `size` bytes to scratchDirectory()/name, replacing what was there; returns the path.
std::filesystem::path writeScratchFile(const std::string& name, const std::uint8_t* data,
                                       std::size_t size);

/// Removes everything in the scratch directory but the names in `keep`.
void clearScratch(std::initializer_list<std::string> keep = {});

}  // namespace sdfdem::fuzz
