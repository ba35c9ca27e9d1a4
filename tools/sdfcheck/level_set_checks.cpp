#include "tools/sdfcheck/level_set_checks.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <openvdb/tree/LeafManager.h>

#include "core/error.h"
#include "sdfgrid/voxel_geometry.h"

namespace sdfdem {

double quantile(std::vector<float>& values, double q) {
    if (values.empty()) return 0.0;
    const std::size_t k =
        std::min(values.size() - 1, static_cast<std::size_t>(q * (values.size() - 1) + 0.5));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
    return values[k];
}

namespace {

struct LeafTally {
    std::size_t active = 0, nonFinite = 0, badInactive = 0, outOfBand = 0, inconsistent = 0;
    std::size_t kinks = 0;
    std::vector<VoxelFinding> nonFiniteAt, badInactiveAt, outOfBandAt, inconsistentAt;
    std::vector<float> eikonal;  // | |∇φ| − 1 | where the stencil is smooth
};

void note(std::vector<VoxelFinding>& list, std::size_t cap, const openvdb::FloatGrid& grid,
          const openvdb::Coord& ijk, double value) {
    if (list.size() < cap) list.push_back({ijk, voxelWorld(grid, ijk), value, 0.0});
}

std::string count(std::size_t n) {
    return fmt::format("{}", n);
}

// The values an inactive voxel or tile may hold: the band's clamps, +exterior outside and
// −interior inside (the contract's interior band, else −background).
struct BandClamps {
    double outside, inside;

    explicit BandClamps(const WallGrid& wall)
        : outside(wall.grid->background()),
          inside(wall.hasContract && wall.contract.interiorBandM > 0
                     ? -wall.contract.interiorBandM
                     : -static_cast<double>(wall.grid->background())) {}

    bool holds(double v) const {
        return std::abs(v - outside) <= 1e-6 * std::abs(outside) ||
               std::abs(v - inside) <= 1e-6 * std::abs(inside);
    }
};

// A sign change between neighbours a, b needs the surface between them, so |φ(a)| + |φ(b)| ≤ h
// for an exact distance; true when a +x, +y or +z neighbour breaks that.
template <typename Accessor>
bool signInconsistent(const Accessor& acc, const openvdb::Coord& ijk, double v, double h) {
    bool inconsistent = false;
    for (int a = 0; a < 3; ++a) {
        openvdb::Coord n = ijk;
        n[a] += 1;
        float w;
        if (!acc.probeValue(n, w) || !std::isfinite(w)) continue;
        if ((v < 0) != (w < 0) && v != 0 && w != 0 && std::abs(v) + std::abs(w) > h * (1 + 1e-3))
            inconsistent = true;
    }
    return inconsistent;
}

// Forward and backward differences disagree along an axis: the stencil straddles a kink of φ
// (an edge of the surface's medial axis or a corner's cone).
template <typename Accessor>
bool straddlesKink(const Accessor& acc, const openvdb::Coord& ijk, double v, double h) {
    bool kink = false;
    for (int a = 0; a < 3 && !kink; ++a) {
        openvdb::Coord up = ijk, down = ijk;
        up[a] += 1;
        down[a] -= 1;
        const double forward = (acc.getValue(up) - v) / h;
        const double backward = (v - acc.getValue(down)) / h;
        kink = std::abs(forward - backward) > 0.25;
    }
    return kink;
}

// Every voxel of one leaf against the level-set rules, the sign consistency and the eikonal
// equation |∇φ| = 1.
template <typename Leaf, typename Accessor>
void tallyLeaf(const Leaf& leaf, const Accessor& acc, const openvdb::FloatGrid& grid,
               const BandClamps& clamps, double h, std::size_t cap, LeafTally& t) {
    for (auto it = leaf.cbeginValueAll(); it; ++it) {
        const double v = *it;
        const openvdb::Coord ijk = it.getCoord();
        if (!std::isfinite(v)) {
            ++t.nonFinite;
            note(t.nonFiniteAt, cap, grid, ijk, v);
            continue;
        }
        if (!it.isValueOn()) {
            if (!clamps.holds(v)) {
                ++t.badInactive;
                note(t.badInactiveAt, cap, grid, ijk, v);
            }
            continue;
        }
        ++t.active;
        if (v > clamps.outside * (1 + 1e-6) || v < clamps.inside * (1 + 1e-6)) {
            ++t.outOfBand;
            note(t.outOfBandAt, cap, grid, ijk, v);
        }
        if (signInconsistent(acc, ijk, v, h)) {
            ++t.inconsistent;
            note(t.inconsistentAt, cap, grid, ijk, v);
        }
        // Eikonal residual by central differences, where the stencil does not straddle a kink.
        Eigen::Vector3d g;
        if (!centralGradient(acc, ijk, h, g)) continue;
        if (straddlesKink(acc, ijk, v, h))
            ++t.kinks;
        else
            t.eikonal.push_back(static_cast<float>(std::abs(g.norm() - 1.0)));
    }
}

// The leaves' tallies added up in leaf order (so independent of the thread count); their
// eikonal residuals moved into `eikonal`.
void mergeTallies(std::vector<LeafTally>& tallies, std::size_t cap, LevelSetReport& report,
                  std::vector<float>& eikonal, std::size_t& kinks) {
    auto append = [cap](std::vector<VoxelFinding>& to, const std::vector<VoxelFinding>& from) {
        for (const auto& f : from)
            if (to.size() < cap) to.push_back(f);
    };
    for (auto& t : tallies) {
        report.activeVoxels += t.active;
        report.nonFinite += t.nonFinite;
        report.badInactive += t.badInactive;
        report.outOfBand += t.outOfBand;
        report.signInconsistent += t.inconsistent;
        kinks += t.kinks;
        append(report.nonFiniteAt, t.nonFiniteAt);
        append(report.badInactiveAt, t.badInactiveAt);
        append(report.outOfBandAt, t.outOfBandAt);
        append(report.signInconsistentAt, t.inconsistentAt);
        eikonal.insert(eikonal.end(), t.eikonal.begin(), t.eikonal.end());
        std::vector<float>().swap(t.eikonal);
    }
}

// Tiles: none may be active; inactive ones must hold a clamp.
void checkTiles(const openvdb::FloatGrid& grid, const BandClamps& clamps, std::size_t cap,
                LevelSetReport& report) {
    for (auto it = grid.tree().cbeginValueAll(); it; ++it) {
        if (it.isVoxelValue()) continue;
        const double v = *it;
        const openvdb::Coord ijk = it.getCoord();
        if (it.isValueOn()) {
            ++report.activeTiles;
            continue;
        }
        if (!std::isfinite(v)) {
            ++report.nonFinite;
            note(report.nonFiniteAt, cap, grid, ijk, v);
        } else if (!clamps.holds(v)) {
            ++report.badInactive;
            note(report.badInactiveAt, cap, grid, ijk, v);
        }
    }
}

void addItem(LevelSetReport& report, const std::string& name, bool pass, std::string measured,
             std::string limit, nlohmann::json details = nlohmann::json::object()) {
    report.items.push_back({"grid", name, pass ? Verdict::Pass : Verdict::Fail, std::move(measured),
                            std::move(limit), std::move(details)});
}

// The background must be the exterior band (the contract's, when the grid has one), a voxel
// at least.
void addBackgroundItem(const WallGrid& wall, LevelSetReport& report) {
    const double h = wall.voxelM;
    const double background = wall.grid->background();
    const bool backgroundOk =
        background >= h * (1 - 1e-6) &&
        (!wall.hasContract || wall.contract.exteriorBandM <= 0 ||
         std::abs(background - wall.contract.exteriorBandM) <= 1e-6 * background);
    addItem(report, "background = exterior band", backgroundOk,
            fmt::format("{:.6g} m ({:.3g} voxels)", background, background / h),
            wall.hasContract ? fmt::format("{:.6g} m, ≥ 1 voxel", wall.contract.exteriorBandM)
                             : "≥ 1 voxel");
}

// The 99th percentile of the eikonal residual (`eikonal` is reordered) against its tolerance.
void addEikonalItem(std::vector<float>& eikonal, std::size_t kinks, const LevelSetTolerances& tol,
                    LevelSetReport& report) {
    double maxE = 0, meanE = 0;
    for (double e : eikonal) maxE = std::max(maxE, e), meanE += e;
    if (!eikonal.empty()) meanE /= eikonal.size();
    const double p99 = quantile(eikonal, 0.99);
    addItem(report, "eikonal | |∇φ| − 1 | (p99)", p99 <= tol.eikonalP99,
            fmt::format("p99 {:.3g}, mean {:.3g}, max {:.3g}", p99, meanE, maxE),
            fmt::format("p99 ≤ {:.3g}", tol.eikonalP99),
            {{"p99", p99},
             {"mean", meanE},
             {"max", maxE},
             {"voxels", eikonal.size()},
             {"kinks_excluded", kinks}});
}

void addContractItem(const WallGrid& wall, LevelSetReport& report) {
    CheckItem meta{"grid",
                   "contract metadata",
                   Verdict::Pass,
                   wall.hasContract && wall.missingKeys.empty() ? "all sdf_ keys" : "",
                   "",
                   {{"missing", wall.missingKeys}, {"generator", wall.contract.generator}}};
    if (!wall.missingKeys.empty()) {
        meta.verdict = Verdict::Warn;
        meta.measured = wall.hasContract ? fmt::format("{} keys missing", wall.missingKeys.size())
                                         : "none (grid of another tool; checked all the same)";
    }
    report.items.push_back(meta);
}

// The grid section's items, in table order, from the counts.
void addItems(const WallGrid& wall, const LevelSetTolerances& tol, const BandClamps& clamps,
              std::vector<float>& eikonal, std::size_t kinks, LevelSetReport& report) {
    addItem(report, "float level set, uniform voxels", true,
            fmt::format("voxel {:.6g} m", wall.voxelM), "");
    addBackgroundItem(wall, report);
    addItem(report, "no active tiles", report.activeTiles == 0, count(report.activeTiles), "0");
    addItem(report, "finite values", report.nonFinite == 0, count(report.nonFinite), "0",
            {{"count", report.nonFinite}, {"at", findingsJson(report.nonFiniteAt, false)}});
    addItem(report, "active values within the band", report.outOfBand == 0, count(report.outOfBand),
            "0", {{"count", report.outOfBand}, {"at", findingsJson(report.outOfBandAt, false)}});
    addItem(report, "inactive values = band clamps", report.badInactive == 0,
            count(report.badInactive), "0",
            {{"count", report.badInactive},
             {"outside", clamps.outside},
             {"inside", clamps.inside},
             {"at", findingsJson(report.badInactiveAt, false)}});
    addItem(report, "sign consistency", report.signInconsistent == 0,
            count(report.signInconsistent), "0",
            {{"count", report.signInconsistent},
             {"at", findingsJson(report.signInconsistentAt, false)}});
    addEikonalItem(eikonal, kinks, tol, report);
    addContractItem(wall, report);
}

}  // namespace

LevelSetReport checkLevelSet(const WallGrid& wall, const LevelSetTolerances& tol,
                             Progress& progress) {
    const openvdb::FloatGrid& grid = *wall.grid;
    const double h = wall.voxelM;
    const BandClamps clamps(wall);
    const std::size_t cap = tol.maxListed;

    openvdb::tree::LeafManager<const openvdb::FloatTree> leaves(grid.tree());
    std::vector<LeafTally> tallies(leaves.leafCount());
    progress.beginStage("grid checks", leaves.leafCount());
    const tbb::blocked_range<std::size_t> all(0, leaves.leafCount(), 16);
    tbb::parallel_for(all, [&](const auto& r) {
        if (progress.wasInterrupted()) return;  // a stop signal: leave the rest undone
        auto acc = grid.getConstUnsafeAccessor();
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            tallyLeaf(leaves.leaf(i), acc, grid, clamps, h, cap, tallies[i]);
            progress.advance();
        }
    });
    progress.endStage();
    if (progress.wasInterrupted()) throw Interrupted();

    LevelSetReport report;
    std::vector<float> eikonal;
    std::size_t kinks = 0;
    mergeTallies(tallies, cap, report, eikonal, kinks);
    checkTiles(grid, clamps, cap, report);
    addItems(wall, tol, clamps, eikonal, kinks, report);
    return report;
}

}  // namespace sdfdem
