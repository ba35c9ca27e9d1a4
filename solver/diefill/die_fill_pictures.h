// The pictures of a die fill (PNG, made by sdfdem itself): front views of shoe and die as the
// high-speed camera of an experiment sees them, particles coloured by speed; the fill maps of
// the die; δ(t) and the projected area(t); for a sweep, δ(v) with the fitted law. And the
// front-view measurements: the frontal projected area of the powder in the shoe and its
// surface profile h(x), measured from a rendered silhouette as in experiments.
#pragma once

#include <filesystem>
#include <string>

#include "solver/diefill/die_fill.h"
#include "solver/diefill/die_fill_record.h"

namespace sdfdem {

struct SweepResult;

/// The silhouette of the powder inside the shoe seen through its front wall (looking along +y),
/// rendered at pixel = d̄/10: its area (m²) and, in `profile`, the surface height above the
/// table per pixel column (shoe frame, m; NaN over empty columns).
double frontProjectedArea(const DieFill& fill, const Simulation& sim, Field2* profile);

/// A front view of shoe and die (all particles, the nearest in front), coloured by speed.
void writeFrontView(const DieFill& fill, const Simulation& sim, const std::string& title,
                    const std::filesystem::path& path);

/// fill_ratio.png (δ(t)) and projected_area.png from the record, into `dir`.
void writeDieFillPlots(const DieFillRecord& record, const DieFill& fill, const std::string& name,
                       const std::filesystem::path& dir);

/// fill_map_top.png and fill_map_cut.png, into `dir`.
void writeFillMapPictures(const FillMaps& maps, const std::string& name,
                          const std::filesystem::path& dir);

/// The PIV-like field at the shoe's front wall (die_fill_fields.h) as a map in the shoe's
/// frame: speed relative to the shoe as colour, (u, w) as arrows, empty bins grey.
void writeVelocityFieldPicture(const VelocityField& field, const std::string& title,
                               const std::filesystem::path& path);

/// sweep.png: δ(v) and the fitted critical-velocity law on log–log axes.
void writeSweepPlot(const SweepResult& sweep, const std::string& name,
                    const std::filesystem::path& path);

}  // namespace sdfdem
