#include "core/memory_size.h"

#include <unistd.h>

#include <cstdlib>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {

std::size_t parseByteSize(const std::string& text, const std::string& what) {
    const char* begin = text.c_str();
    char* end = nullptr;
    const double number = std::strtod(begin, &end);
    std::string unit(end);
    double scale = 0;
    if (unit.empty() || unit == "B")
        scale = 1;
    else if (unit == "K" || unit == "KiB" || unit == "k")
        scale = 1024.0;
    else if (unit == "M" || unit == "MiB")
        scale = 1024.0 * 1024;
    else if (unit == "G" || unit == "GiB")
        scale = 1024.0 * 1024 * 1024;
    else if (unit == "T" || unit == "TiB")
        scale = 1024.0 * 1024 * 1024 * 1024;
    if (end == begin || scale == 0 || !(number > 0)) {
        throw UsageError(fmt::format("{}: '{}' is not a memory size", what, text),
                         "write e.g. 8GiB, 512MiB or 2G");
    }
    const double bytes = number * scale;
    if (!(bytes < 1.8e19)) return std::numeric_limits<std::size_t>::max();  // "no limit"
    return static_cast<std::size_t>(bytes);
}

std::size_t defaultMemoryLimit() {
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long pageSize = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || pageSize <= 0) return std::size_t(8) << 30;
    return static_cast<std::size_t>(0.8 * static_cast<double>(pages) * pageSize);
}

std::string formatBytes(double bytes) {
    if (bytes >= 1073741824.0) return fmt::format("{:.1f} GiB", bytes / 1073741824.0);
    if (bytes >= 1048576.0) return fmt::format("{:.1f} MiB", bytes / 1048576.0);
    return fmt::format("{:.1f} KiB", bytes / 1024.0);
}

}  // namespace sdfdem
