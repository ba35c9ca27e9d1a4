#include "imaging/colormap.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace sdfdem {

ColourMap::ColourMap(std::vector<Rgb> stops, std::string name)
    : stops_(std::move(stops)), name_(std::move(name)) {
    SDFDEM_ASSERT(stops_.size() >= 2, "a colour map needs two stops");
}

ColourMap ColourMap::viridis() {
    // matplotlib's viridis sampled at t = 0, 1/16, …, 1; linear between is within a few levels.
    return ColourMap({{68, 1, 84},
                      {72, 24, 106},
                      {71, 45, 123},
                      {66, 64, 134},
                      {59, 82, 139},
                      {51, 99, 141},
                      {44, 114, 142},
                      {38, 130, 142},
                      {33, 145, 140},
                      {31, 159, 136},
                      {39, 173, 129},
                      {61, 188, 116},
                      {92, 200, 99},
                      {129, 211, 77},
                      {170, 220, 50},
                      {213, 226, 26},
                      {253, 231, 37}},
                     "viridis");
}

ColourMap ColourMap::rdBu() {
    return ColourMap({{5, 48, 97}, {67, 147, 195}, {247, 247, 247}, {214, 96, 77}, {103, 0, 31}},
                     "RdBu");
}

ColourMap ColourMap::greys() {
    return ColourMap({{255, 255, 255}, {0, 0, 0}}, "greys");
}

Rgb ColourMap::at(double t) const {
    if (!(t >= 0)) t = 0;  // also NaN
    t = std::min(t, 1.0);
    const double s = t * static_cast<double>(stops_.size() - 1);
    const std::size_t k = std::min(static_cast<std::size_t>(s), stops_.size() - 2);
    return mix(stops_[k], stops_[k + 1], s - static_cast<double>(k));
}

double ColourMap::normalise(double value, double lo, double hi) {
    return hi > lo ? (value - lo) / (hi - lo) : 0.5;
}

Rgb seriesColour(std::size_t index) {
    static const Rgb palette[10] = {
        {31, 119, 180}, {255, 127, 14},  {44, 160, 44},   {214, 39, 40},  {148, 103, 189},
        {140, 86, 75},  {227, 119, 194}, {127, 127, 127}, {188, 189, 34}, {23, 190, 207}};
    return palette[index % 10];
}

}  // namespace sdfdem
