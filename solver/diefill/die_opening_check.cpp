// Coarse-grained parcels against the die's narrowest opening (die_opening_check.h).
#include "solver/diefill/die_opening_check.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "solver/engine/insertion.h"
#include "solver/scenario/coarse_grain.h"

namespace sdfdem {

namespace {

// Parcels fewer than this across an opening fill it as a few grains, not as a bulk.
constexpr double kParcelsAcross = 3.0;

// The coarse-grained material's coarse_grain key, for the message.
std::string whereLambda(const Scenario& s) {
    for (const InsertionSpec& ins : s.insertions)
        for (const MaterialSpec& m : s.materials)
            if (m.name == ins.material && m.coarseGrain != 1.0 && !m.whereCoarseGrain.empty())
                return m.whereCoarseGrain;
    return s.dieFill.where;
}

// The largest λ (3 significant digits, rounded down) that keeps parcels under `width`.
double lambdaBelow(double width, double originalDiameter) {
    const double bound = width / originalDiameter;
    const double scale = std::pow(10.0, std::floor(std::log10(bound)) - 2.0);
    double lambda = std::floor(bound / scale) * scale;
    if (lambda * originalDiameter >= width) lambda -= scale;
    return lambda;
}

}  // namespace

void checkParcelsPassDieOpening(const Scenario& s, const Simulation& sim,
                                const std::function<void(const std::string&)>& warn) {
    const double lambda = runCoarseGrain(s);
    if (lambda == 1.0 || s.insertions.empty()) return;
    const auto dieWall = std::find_if(sim.walls().begin(), sim.walls().end(),
                                      [&](const Wall& w) { return w.name == s.dieFill.dieWall; });
    if (dieWall == sim.walls().end()) return;  // the scenario parser checked the name
    const WallShape& die = dieWall->shape;
    double parcel = 0.0;
    for (const InsertionSpec& ins : s.insertions)
        parcel = std::max(parcel, largestDiameter(ins.diameter));
    const double original = parcel / lambda;
    const std::string dieName = s.dieFill.dieWall;
    if (!die.opening()) {
        if (warn)
            warn(
                fmt::format("the grid of die '{}' records no narrowest opening (another tool's "
                            "grid, or an older mesh2sdf's), so parcels of {:.4g} mm cannot be "
                            "checked against it; make the grid again with mesh2sdf",
                            dieName, parcel * 1e3));
        return;
    }
    const WallOpening& o = *die.opening();
    if (!o.found()) {
        if (parcel >= o.searchM && warn)
            warn(
                fmt::format("the openings of die '{}' were measured up to {:.4g} mm and none "
                            "is narrower; parcels of {:.4g} mm are wider than that, so whether "
                            "they pass its narrowest feature is not known; make the grid again "
                            "with mesh2sdf --opening-search {:.3g}mm",
                            dieName, o.searchM * 1e3, parcel * 1e3, 2e3 * parcel));
        return;
    }
    const std::string opening = fmt::format(
        "the narrowest opening of die '{}', {:.4g} mm wide at ({:.4g}, {:.4g}, "
        "{:.4g}) mm of its grid",
        dieName, o.widthM * 1e3, o.at.x() * 1e3, o.at.y() * 1e3, o.at.z() * 1e3);
    if (parcel >= o.widthM) {
        const double pass = lambdaBelow(o.widthM, original);
        throw UsageError(
            fmt::format("{}: parcels up to {:.4g} mm (λ = {:.4g} × {:.4g} mm) cannot pass {}",
                        whereLambda(s), parcel * 1e3, lambda, original * 1e3, opening),
            pass >= 1.0 ? fmt::format("use coarse_grain = {:.4g} or less, so that the parcels "
                                      "pass it",
                                      pass)
                        : fmt::format("the powder's own largest particles, {:.4g} mm, do not "
                                      "pass it either: use coarse_grain = 1 with this die",
                                      original * 1e3));
    }
    if (kParcelsAcross * parcel > o.widthM && warn) {
        const double three = lambdaBelow(o.widthM / kParcelsAcross, original);
        warn(fmt::format(
            "{} holds {:.2g} parcels of {:.4g} mm across: the coarse-grain model "
            "does not resolve the fill there ({})",
            opening, o.widthM / parcel, parcel * 1e3,
            three >= 1.0 ? fmt::format("coarse_grain = {:.4g} or less puts 3 across", three)
                         : std::string("even the powder's own particles are fewer than 3 "
                                       "across")));
    }
}

}  // namespace sdfdem
