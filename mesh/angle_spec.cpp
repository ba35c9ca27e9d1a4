#include "mesh/angle_spec.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {

double parseAngle(const std::string& text, const std::string& what) {
    const char* begin = text.c_str();
    char* end = nullptr;
    const double number = std::strtod(begin, &end);
    std::string unit(end);
    while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.front())))
        unit.erase(unit.begin());
    double radians = 0;
    if (unit == "deg" || unit == "°")
        radians = number * M_PI / 180.0;
    else if (unit == "rad")
        radians = number;
    if (end == begin || !std::isfinite(number) || (unit != "deg" && unit != "°" && unit != "rad")) {
        throw UsageError(fmt::format("{}: '{}' is not an angle", what, text),
                         "write a number with a unit, e.g. 20deg or 0.35rad");
    }
    if (!(radians > 0)) {
        throw UsageError(fmt::format("{}: '{}' must be positive", what, text),
                         "write a positive angle, e.g. 20deg");
    }
    return radians;
}

}  // namespace sdfdem
