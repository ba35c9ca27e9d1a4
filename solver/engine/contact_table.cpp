#include "solver/engine/contact_table.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {

ContactTable::ContactTable(const Scenario& s) {
    count_ = static_cast<std::uint32_t>(s.materials.size());
    for (const auto& m : s.materials) names_.push_back(m.name);
    laws_.resize(static_cast<std::size_t>(count_) * count_);
    const double kn = s.contact.normalStiffness;
    const double kt =
        s.contact.tangentialStiffness >= 0.0 ? s.contact.tangentialStiffness : 2.0 / 7.0 * kn;
    for (std::uint32_t a = 0; a < count_; ++a) {
        for (std::uint32_t b = 0; b < count_; ++b) {
            const MaterialSpec& ma = s.materials[a];
            const MaterialSpec& mb = s.materials[b];
            // Coarse grain (docs/coarse_grain.md): parcels of ratio λ keep the overlap per
            // diameter, the restitution and the friction of the powder when k' = λ k (so that
            // δ'/d' = δ/d both under a bed's weight and in an impact) and, for absolute
            // damping, η' = λ² η (η ∝ √(m k), m' = λ³ m). A wall material has λ = 1, so a
            // pair's λ is its powder's. λ = 1 multiplies by 1: today's laws, bit for bit.
            const double lambda = std::max(ma.coarseGrain, mb.coarseGrain);
            PairLaw law;
            law.kn = lambda * kn;
            law.kt = lambda * kt;
            law.absoluteDamping = s.contact.absoluteDamping;
            law.etaN = lambda * lambda * s.contact.normalDamping;
            law.etaT = lambda * lambda * s.contact.tangentialDamping;
            law.coarseGrain = lambda;
            // Without an override, a pair takes the lower restitution and the mean friction
            // of its two materials (the common choice of LIGGGHTS users' per-pair tables).
            law.restitution = std::min(ma.restitution, mb.restitution);
            law.mu = 0.5 * (ma.friction + mb.friction);
            law.muRoll = 0.5 * (ma.rollingFriction + mb.rollingFriction);
            for (const PairSpec& p : s.pairs) {
                const bool match = (p.materialA == ma.name && p.materialB == mb.name) ||
                                   (p.materialA == mb.name && p.materialB == ma.name);
                if (!match) continue;
                if (p.restitution) law.restitution = *p.restitution;
                if (p.friction) law.mu = *p.friction;
                if (p.rollingFriction) law.muRoll = *p.rollingFriction;
            }
            law.beta = dampingRatioFactor(law.restitution);
            law.betaSqrtKn = law.beta * std::sqrt(law.kn);
            law.betaSqrtKt = law.beta * std::sqrt(law.kt);
            laws_[a * count_ + b] = law;
        }
    }
}

std::uint32_t ContactTable::materialIndex(const std::string& name, const std::string& where) const {
    for (std::uint32_t k = 0; k < count_; ++k)
        if (names_[k] == name) return k;
    throw UsageError(fmt::format("{}: material '{}' is not defined", where, name),
                     "add a [[material]] with that name");
}

}  // namespace sdfdem
