// How much memory a mesh2sdf run may use (--max-memory, default 80% of the machine's RAM), and
// the refusal of a run whose estimated need is above it, before anything large is allocated.
//
// Example:
//   std::size_t limit = parseByteSize("8GiB", "--max-memory");
//   checkMemoryNeed(estimateNarrowBandBytes(diagnosis, band, winding), limit);
#pragma once

#include <cstddef>

#include "core/memory_size.h"  // parseByteSize, defaultMemoryLimit

namespace sdfdem {

/// Throws UsageError, with the estimate and what to change, when `estimatedBytes` > `limit`.
void checkMemoryNeed(std::size_t estimatedBytes, std::size_t limit);

}  // namespace sdfdem
