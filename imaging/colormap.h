// Colour maps for scalar values and a palette for plot series.
//
// A ColourMap turns t ∈ [0, 1] into a colour by linear interpolation between stops. viridis
// (perceptually uniform, readable in grey and by the colour-blind) is the default for
// magnitudes: speed, packing fraction. rdBu (ColorBrewer RdBu reversed: blue, white, red) is
// for signed quantities centred on zero, such as φ. seriesColour(i) gives distinct line colours
// (the Tableau 10 palette that matplotlib uses).
//
// Example:
//   const ColourMap map = ColourMap::viridis();
//   Rgb c = map.at(map.normalise(speed, 0.0, 0.5));   // 0 → dark purple, 0.5 m/s → yellow
//   Rgb line = seriesColour(1);                       // orange
#pragma once

#include <string>
#include <vector>

#include "imaging/canvas.h"

namespace sdfdem {

class ColourMap {
  public:
    /// @param stops  colours at equally spaced t from 0 to 1 (at least two)
    /// @param name   for messages and documentation
    ColourMap(std::vector<Rgb> stops, std::string name);

    static ColourMap viridis();
    /// Blue (t = 0), near white (t = 0.5), red (t = 1).
    static ColourMap rdBu();
    /// White (t = 0) to black (t = 1).
    static ColourMap greys();

    /// The colour at t, clamped to [0, 1]; NaN gives the stop at 0.
    Rgb at(double t) const;
    /// (value − lo) / (hi − lo), or 0.5 when the range is empty.
    static double normalise(double value, double lo, double hi);
    const std::string& name() const { return name_; }

  private:
    std::vector<Rgb> stops_;
    std::string name_;
};

/// The colour drawn where a map has no data (NaN): light grey, absent from every map above.
inline constexpr Rgb kNoDataColour{214, 214, 214};

/// Distinct colours for plot series, cycling after ten.
Rgb seriesColour(std::size_t index);

}  // namespace sdfdem
