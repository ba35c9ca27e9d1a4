// A hash grid of spheres for the overlap tests of insertion: cells of the largest diameter, so
// a sphere can overlap only spheres in its own cell and the 26 around it.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "solver/engine/vec3.h"

namespace sdfdem {

class SphereGrid {
  public:
    explicit SphereGrid(double cell) : cell_(cell) {}
    void add(const Vec3& x, double r) {
        const std::size_t k = centres_.size();
        centres_.push_back(x);
        radii_.push_back(r);
        cells_[key(x)].push_back(k);
    }
    bool overlaps(const Vec3& x, double r) const {
        const auto c = coords(x);
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    auto it = cells_.find(pack(c[0] + dx, c[1] + dy, c[2] + dz));
                    if (it == cells_.end()) continue;
                    for (std::size_t k : it->second) {
                        const double reach = r + radii_[k];
                        if ((centres_[k] - x).squaredNorm() < reach * reach) return true;
                    }
                }
        return false;
    }

  private:
    std::array<std::int64_t, 3> coords(const Vec3& x) const {
        return {static_cast<std::int64_t>(std::floor(x.x() / cell_)),
                static_cast<std::int64_t>(std::floor(x.y() / cell_)),
                static_cast<std::int64_t>(std::floor(x.z() / cell_))};
    }
    static std::uint64_t pack(std::int64_t i, std::int64_t j, std::int64_t k) {
        return (static_cast<std::uint64_t>(i & 0x1fffff) << 42) |
               (static_cast<std::uint64_t>(j & 0x1fffff) << 21) |
               static_cast<std::uint64_t>(k & 0x1fffff);
    }
    std::uint64_t key(const Vec3& x) const {
        const auto c = coords(x);
        return pack(c[0], c[1], c[2]);
    }
    double cell_;
    std::vector<Vec3> centres_;
    std::vector<double> radii_;
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells_;
};

}  // namespace sdfdem
