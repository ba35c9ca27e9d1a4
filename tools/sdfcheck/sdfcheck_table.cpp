#include "tools/sdfcheck/sdfcheck_table.h"

#include <cmath>
#include <ostream>

#include <fmt/format.h>

namespace sdfdem {

namespace {

void printItem(std::ostream& out, const CheckItem& c) {
    out << fmt::format("  {:<34} {:<5} {}{}\n", c.name, verdictName(c.verdict), c.measured,
                       c.limit.empty() ? "" : "   (limit " + c.limit + ")");
}

void printItems(std::ostream& out, const std::vector<CheckItem>& items) {
    std::string section;
    for (const CheckItem& c : items) {
        if (c.section != section) out << "\n" << (section = c.section) << " checks\n";
        printItem(out, c);
    }
}

// The error statistics by |d| band and the worst voxels, in voxels and world millimetres.
void printComparison(std::ostream& out, const MeshComparison& comparison, double h) {
    out << "\n  error by distance band (voxels)   |d| band    voxels       max       mean        "
           "RMS        p99\n";
    for (std::size_t b = 0; b < comparison.byBand.size(); ++b) {
        const ErrorStats& s = comparison.byBand[b];
        out << fmt::format("  {:>38}  [{}, {})  {:>9}  {:>9.3g}  {:>9.3g}  {:>9.3g}  {:>9.3g}\n",
                           "", b, b + 1, s.voxels, s.max / h, s.mean / h, s.rms / h, s.p99 / h);
    }
    out << "\n  worst voxels (world mm: value, exact)\n";
    for (const auto& w : comparison.worst)
        out << fmt::format("    ({:9.4f}, {:9.4f}, {:9.4f})  {:+.6g}  {:+.6g}  error {:.3g} vox\n",
                           w.world.x() * 1e3, w.world.y() * 1e3, w.world.z() * 1e3, w.value * 1e3,
                           w.expected * 1e3, std::abs(w.value - w.expected) / h);
}

}  // namespace

void printSdfCheckTable(std::ostream& out, const std::filesystem::path& gridFile,
                        const WallGrid& wall, const SdfCheckFindings& f) {
    const double h = wall.voxelM;
    out << fmt::format(
        "sdfcheck {}: grid '{}', voxel {:.6g} m, {} active voxels, band +{:.4g}/−{:.4g} mm\n",
        gridFile.string(), wall.name, h, f.levelSet.activeVoxels, wall.exteriorBandM * 1e3,
        wall.interiorBandM * 1e3);
    for (const auto& n : f.notes) out << "  note: " << n << "\n";
    printItems(out, f.items);
    if (f.comparison) printComparison(out, *f.comparison, h);
    for (const auto& p : f.pictures) out << "  picture: " << p.file.string() << "\n";
    out << (f.passed ? "\nPASS: every tolerance holds\n" : "\nFAIL: see the checks marked FAIL\n");
}

}  // namespace sdfdem
