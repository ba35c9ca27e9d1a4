#include "solver/engine/contact_table.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {
namespace {

const PairSpec* pairSpecOf(const Scenario& s, const MaterialSpec& a, const MaterialSpec& b) {
    for (const PairSpec& p : s.pairs)
        if ((p.materialA == a.name && p.materialB == b.name) ||
            (p.materialA == b.name && p.materialB == a.name))
            return &p;
    return nullptr;
}

/// The linear law's stiffness and damping, for parcels of ratio λ. Coarse grain
/// (docs/coarse_grain.md): parcels keep the overlap per diameter, the restitution and the
/// friction of the powder when k' = λ k (so that δ'/d' = δ/d both under a bed's weight and in
/// an impact) and, for absolute damping, η' = λ² η (η ∝ √(m k), m' = λ³ m). λ = 1 multiplies
/// by 1: today's laws, bit for bit.
void setLinear(const ContactSpec& c, double lambda, PairLaw& law) {
    const double kn = c.normalStiffness;
    const double kt = c.tangentialStiffness >= 0.0 ? c.tangentialStiffness : 2.0 / 7.0 * kn;
    law.kn = lambda * kn;
    law.kt = lambda * kt;
    law.absoluteDamping = c.absoluteDamping;
    law.etaN = lambda * lambda * c.normalDamping;
    law.etaT = lambda * lambda * c.tangentialDamping;
}

/// Hertz–Mindlin's effective moduli (contact_law.h). Parcels need no scaling: with Y and ν
/// unchanged, F_n(λδ; λR) = λ² F_n(δ; R), as the bed's contact forces p d² scale, and the
/// impact energy ∫F dδ scales as λ³, as the mass does (docs/coarse_grain.md).
void setHertz(const MaterialSpec& a, const MaterialSpec& b, PairLaw& law) {
    law.features |= kHertz;
    law.youngEff = 1.0 / ((1.0 - a.poissonRatio * a.poissonRatio) / a.youngsModulus +
                          (1.0 - b.poissonRatio * b.poissonRatio) / b.youngsModulus);
    law.shearEff = 1.0 / (2.0 * (2.0 - a.poissonRatio) * (1.0 + a.poissonRatio) / a.youngsModulus +
                          2.0 * (2.0 - b.poissonRatio) * (1.0 + b.poissonRatio) / b.youngsModulus);
    law.hertzKn = 4.0 / 3.0 * law.youngEff;
    law.hertzKt = 8.0 * law.shearEff;
    const double tsuji = std::sqrt(5.0 / 6.0) * law.beta;
    law.hertzEtaN = tsuji * std::sqrt(2.0 * law.youngEff);
    law.hertzEtaT = tsuji * std::sqrt(8.0 * law.shearEff);
}

/// JKR's constants for a Hertz pair of effective modulus Y* (contact_law.h): with W the work of
/// adhesion, δ = a²/R* − √(2πW a / Y*) and F = 4/3 Y* a³/R* − √(8πW Y* a³); the contact breaks at
/// δ_c = −(3/4) (π² W² R* / Y*²)^{1/3}. Parcels of ratio λ get W' = λ W (docs/coarse_grain.md):
/// with R' = λ R it scales every length of the contact (a, δ_c, the resting overlap) by λ, the
/// forces by λ² and the loop's energy by λ³, as the parcel's mass, so the sticking speed is
/// the powder's. λ = 1: the scenario's W.
void setJkr(double w, double lambda, PairLaw& law) {
    law.features |= kJkr;
    w *= lambda;
    law.workOfAdhesion = w;
    law.jkrIndent = std::sqrt(2.0 * M_PI * w / law.youngEff);
    law.jkrAdhesion = std::sqrt(8.0 * M_PI * w * law.youngEff);
    law.jkrBreak = 0.75 * std::cbrt(M_PI * M_PI * w * w / (law.youngEff * law.youngEff));
}

/// Refuses a pair whose law lacks an input, naming the section to complete.
void checkInputs(const Scenario& s, const MaterialSpec& a, const MaterialSpec& b,
                 const PairSpec* pair, ContactModel model) {
    const std::string what = fmt::format("the pair '{}'/'{}'", a.name, b.name);
    if (model == ContactModel::Hertz) {
        for (const MaterialSpec* m : {&a, &b})
            if (!(m->youngsModulus > 0.0))
                throw UsageError(
                    fmt::format("{}: required key 'youngs_modulus' is missing: {} uses the "
                                "Hertz law ({})",
                                m->where, what,
                                pair && pair->model ? pair->where : s.contact.whereModel),
                    "give the material's Young's modulus in Pa (and poisson_ratio, default "
                    "0.25); DEM studies often lower it to 1e7–1e8 Pa for a longer time step");
    } else if (!(s.contact.normalStiffness > 0.0)) {
        throw UsageError(
            fmt::format("{}: required key 'normal_stiffness' is missing: {} uses the linear law{}",
                        s.contact.where, what,
                        pair && pair->model ? fmt::format(" ({})", pair->where) : ""),
            "give [contact] normal_stiffness in N/m for the linear pairs");
    }
}

/// Simplified JKR (k_c) or JKR (W) on the pair's law, or a refusal naming the key that its
/// cohesion does not use or lacks.
void setCohesion(const Scenario& s, const PairSpec* p, ContactModel model, CohesionModel cohesion,
                 double cohesionDensity, double workOfAdhesion, double lambda, PairLaw& law) {
    const std::string& where = p ? p->where : s.contact.where;
    if (cohesion == CohesionModel::Sjkr) {
        if (!(cohesionDensity > 0.0))
            throw UsageError(fmt::format("{}: required key 'cohesion_energy_density' is missing "
                                         "(cohesion = \"sjkr\")",
                                         where),
                             "give k_c in J/m³ (the cohesion force is k_c times the contact area)");
        law.features |= kCohesion;
        law.cohesion = cohesionDensity;
    } else if (p && p->cohesionEnergyDensity) {
        throw UsageError(
            fmt::format("{}: key 'cohesion_energy_density': the pair has no "
                        "simplified-JKR cohesion ([contact] cohesion = \"{}\")",
                        p->where, s.contact.cohesion == CohesionModel::Jkr ? "jkr" : "none"),
            "add cohesion = \"sjkr\" to the pair, or remove the key");
    }
    if (cohesion == CohesionModel::Jkr) {
        if (model != ContactModel::Hertz)
            throw UsageError(
                fmt::format("{}: cohesion = \"jkr\" on a pair with the linear law", where),
                "JKR adhesion acts on Hertz contacts: give the pair model = "
                "\"hertz\", or use cohesion = \"sjkr\"");
        if (!(workOfAdhesion > 0.0))
            throw UsageError(fmt::format("{}: required key 'work_of_adhesion' is missing "
                                         "(cohesion = \"jkr\")",
                                         where),
                             "give W in J/m² (twice the surface energy γ of like surfaces)");
        setJkr(workOfAdhesion, lambda, law);
    } else if (p && p->workOfAdhesion) {
        throw UsageError(
            fmt::format("{}: key 'work_of_adhesion': the pair has no JKR cohesion "
                        "([contact] cohesion = \"{}\")",
                        p->where, s.contact.cohesion == CohesionModel::Sjkr ? "sjkr" : "none"),
            "add cohesion = \"jkr\" to the pair, or remove the key");
    }
}

}  // namespace

ContactTable::ContactTable(const Scenario& s) {
    count_ = static_cast<std::uint32_t>(s.materials.size());
    for (const auto& m : s.materials) names_.push_back(m.name);
    laws_.resize(static_cast<std::size_t>(count_) * count_);
    for (std::uint32_t a = 0; a < count_; ++a) {
        for (std::uint32_t b = 0; b < count_; ++b) {
            const MaterialSpec& ma = s.materials[a];
            const MaterialSpec& mb = s.materials[b];
            const PairSpec* p = pairSpecOf(s, ma, mb);
            // A wall material has λ = 1, so a pair's λ is its powder's.
            const double lambda = std::max(ma.coarseGrain, mb.coarseGrain);
            PairLaw law;
            law.coarseGrain = lambda;
            // Without an override, a pair takes the lower restitution and the mean friction
            // of its two materials (the common choice of LIGGGHTS users' per-pair tables).
            law.restitution = std::min(ma.restitution, mb.restitution);
            law.mu = 0.5 * (ma.friction + mb.friction);
            law.muRoll = 0.5 * (ma.rollingFriction + mb.rollingFriction);
            ContactModel model = s.contact.model;
            CohesionModel cohesion = s.contact.cohesion;
            double cohesionDensity = s.contact.cohesionEnergyDensity;
            double workOfAdhesion = s.contact.workOfAdhesion;
            bool limitForce = s.contact.limitForce;
            if (p) {
                if (p->restitution) law.restitution = *p->restitution;
                if (p->friction) law.mu = *p->friction;
                if (p->rollingFriction) law.muRoll = *p->rollingFriction;
                model = p->model.value_or(model);
                cohesion = p->cohesion.value_or(cohesion);
                cohesionDensity = p->cohesionEnergyDensity.value_or(cohesionDensity);
                workOfAdhesion = p->workOfAdhesion.value_or(workOfAdhesion);
                limitForce = p->limitForce.value_or(limitForce);
            }
            checkInputs(s, ma, mb, p, model);
            law.beta = dampingRatioFactor(law.restitution);
            if (model == ContactModel::Hertz) {
                setHertz(ma, mb, law);
            } else {
                setLinear(s.contact, lambda, law);
                law.betaSqrtKn = law.beta * std::sqrt(law.kn);
                law.betaSqrtKt = law.beta * std::sqrt(law.kt);
            }
            setCohesion(s, p, model, cohesion, cohesionDensity, workOfAdhesion, lambda, law);
            if (limitForce) law.features |= kLimitForce;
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
