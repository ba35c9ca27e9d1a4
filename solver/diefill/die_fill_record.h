// diefill.h5: what a die fill measured, for analysis outside sdfdem (h5py, MATLAB, ParaView's
// HDF5 reader) and for the pictures:
//   /series/{time, fill_ratio, die_mass, projected_area, shoe_x}   one value per interval
//   /piv/NNNNNN/{u, w, count}  the velocity field at the shoe's front wall (attrs: time, grid)
//   /profile/NNNNNN/height     the powder surface h(x) in the shoe seen from the front
//   /fill_map/{top, cut}       packing fraction in the die at the end (attrs: grid)
//   attribute coarse_grain     the powder's coarse-grain ratio λ (masses are the powder's;
//                              each parcel stands for λ³ of its particles)
// The whole file is rewritten atomically at every checkpoint and at the end, so it is never
// half-written; a restart reads back what was recorded up to its checkpoint.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "solver/diefill/die_fill_fields.h"

namespace sdfdem {

struct DieFillSample {
    double time = 0.0;
    double fillRatio = 0.0;
    double dieMass = 0.0;
    double projectedArea = 0.0;  ///< m², the powder's silhouette in the shoe from the front
    double shoeX = 0.0;          ///< m
    VelocityField velocity;
    Field2 profile;  ///< nv = 1: surface height above the table per column, m
};

class DieFillRecord {
  public:
    void add(DieFillSample sample) { samples_.push_back(std::move(sample)); }
    void setFillMaps(FillMaps maps) { maps_ = std::move(maps); }
    void setCoarseGrain(double lambda) { coarseGrain_ = lambda; }
    const std::vector<DieFillSample>& samples() const { return samples_; }
    const std::optional<FillMaps>& fillMaps() const { return maps_; }

    /// Writes diefill.h5 atomically.
    void write(const std::filesystem::path& path) const;
    /// Reads the samples with time ≤ `upTo` back (a restart); nothing when the file is missing.
    static DieFillRecord read(const std::filesystem::path& path, double upTo);

  private:
    std::vector<DieFillSample> samples_;
    std::optional<FillMaps> maps_;
    double coarseGrain_ = 1.0;
};

}  // namespace sdfdem
