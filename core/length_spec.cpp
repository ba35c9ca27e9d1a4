#include "core/length_spec.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {

double unitToMetres(const std::string& unit, const std::string& what) {
    if (unit == "m") return 1.0;
    if (unit == "cm") return 1e-2;
    if (unit == "mm") return 1e-3;
    if (unit == "um") return 1e-6;
    if (unit == "in") return 0.0254;
    throw UsageError(fmt::format("{}: unknown unit '{}'", what, unit),
                     "use one of m, cm, mm, um, in");
}

LengthSpec parseLength(const std::string& text, const std::string& what,
                       const std::string& defaultUnit) {
    const char* begin = text.c_str();
    char* end = nullptr;
    const double number = std::strtod(begin, &end);
    if (end == begin || !std::isfinite(number)) {
        throw UsageError(fmt::format("{}: '{}' is not a length", what, text),
                         "write a number with a unit, e.g. 1.5mm, 0.2m or 4vox");
    }
    std::string unit(end);
    while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.front())))
        unit.erase(unit.begin());
    if (unit.empty()) unit = defaultUnit;
    if (unit.empty()) {
        throw UsageError(fmt::format("{}: '{}' has no unit", what, text),
                         "write the unit, e.g. 1.5mm, 0.2m or 4vox");
    }
    LengthSpec spec;
    spec.text = text;
    if (unit == "vox" || unit == "voxel" || unit == "voxels") {
        spec.inVoxels = true;
        spec.value = number;
    } else {
        spec.value = number * unitToMetres(unit, fmt::format("{} '{}'", what, text));
    }
    return spec;
}

}  // namespace sdfdem
