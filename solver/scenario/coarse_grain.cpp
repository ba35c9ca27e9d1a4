// The coarse-grain model's scenario side (coarse_grain.h).
#include "solver/scenario/coarse_grain.h"

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {

DiameterSpec parcelDiameters(const DiameterSpec& original, double lambda) {
    if (lambda == 1.0) return original;
    DiameterSpec d = original;
    d.value *= lambda;
    d.mean *= lambda;
    d.std *= lambda;
    d.min *= lambda;
    d.max *= lambda;
    return d;
}

namespace {

const MaterialSpec* materialNamed(const Scenario& s, const std::string& name) {
    for (const MaterialSpec& m : s.materials)
        if (m.name == name) return &m;
    return nullptr;
}

std::string whereOfRatio(const MaterialSpec& m) {
    return m.whereCoarseGrain.empty() ? m.where : m.whereCoarseGrain;
}

}  // namespace

double coarseGrainOf(const Scenario& s, const std::string& name) {
    const MaterialSpec* m = materialNamed(s, name);
    return m ? m->coarseGrain : 1.0;
}

double runCoarseGrain(const Scenario& s) {
    return s.insertions.empty() ? 1.0 : coarseGrainOf(s, s.insertions.front().material);
}

void checkCoarseGrain(const Scenario& s) {
    const MaterialSpec* first = nullptr;
    for (const InsertionSpec& ins : s.insertions) {
        const MaterialSpec* m = materialNamed(s, ins.material);
        if (!m) continue;
        if (!first) first = m;
        if (m->coarseGrain != first->coarseGrain)
            throw UsageError(
                fmt::format("{}: coarse_grain = {} differs from material '{}' (coarse_grain = {}, "
                            "{}), which particles are also inserted with: parcels of two ratios "
                            "would touch, and their contact has no consistent scaling",
                            whereOfRatio(*m), m->coarseGrain, first->name, first->coarseGrain,
                            whereOfRatio(*first)),
                "give every powder of the run the same coarse_grain (docs/coarse_grain.md)");
    }
    for (const MaterialSpec& m : s.materials) {
        if (m.coarseGrain == 1.0) continue;
        bool inserted = false;
        for (const InsertionSpec& ins : s.insertions) inserted |= ins.material == m.name;
        if (!inserted)
            throw UsageError(
                fmt::format("{}: coarse_grain = {} on material '{}', which no [[insertion]] uses: "
                            "the ratio belongs to a powder, and walls are not coarse-grained",
                            whereOfRatio(m), m.coarseGrain, m.name),
                "remove coarse_grain from this material, or put it on the powder's");
    }
}

}  // namespace sdfdem
