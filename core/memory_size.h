// Memory sizes as the programs' --max-memory flags write them, and the default limit: 80% of
// the machine's physical memory, so that a run too large for it is refused with its estimate
// instead of being killed by the kernel half-way.
//
// Example:
//   std::size_t limit = options.maxMemory.empty() ? defaultMemoryLimit()
//                                                 : parseByteSize(options.maxMemory,
//                                                 "--max-memory");
#pragma once

#include <cstddef>
#include <string>

namespace sdfdem {

/// Bytes from "8GiB", "512MiB", "2G", "1000000" (bytes); throws UsageError. A size past what
/// a size_t holds is the largest one ("no limit").
std::size_t parseByteSize(const std::string& text, const std::string& what);

/// 80% of the machine's physical memory.
std::size_t defaultMemoryLimit();

/// "3.4 GiB", "512.0 MiB", "20.0 KiB": a size for a message.
std::string formatBytes(double bytes);

}  // namespace sdfdem
