#include "tools/mesh2sdf/memory_limit.h"

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {

void checkMemoryNeed(std::size_t estimatedBytes, std::size_t limit) {
    if (estimatedBytes <= limit) return;
    throw UsageError(fmt::format("the grid would need about {:.1f} GiB, more than the limit "
                                 "of {:.1f} GiB",
                                 estimatedBytes / 1073741824.0, limit / 1073741824.0),
                     fmt::format("choose a larger --voxel (twice the voxel needs a quarter of "
                                 "the memory), or raise --max-memory"));
}

}  // namespace sdfdem
