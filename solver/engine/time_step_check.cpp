#include "solver/engine/time_step_check.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "solver/engine/insertion.h"
#include "solver/engine/particles.h"

namespace sdfdem {
namespace {

/// 2 ∫₀¹ dx / √(1 − x^{5/2}): the Hertz impact's duration in units of δ_max / v.
const double kHertzDurationFactor =
    2.0 * 0.4 * std::tgamma(0.4) * std::sqrt(M_PI) / std::tgamma(0.9);

double norm(const Vec3Spec& v) {
    return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/// The fastest translation a wall's motion prescribes.
double wallSpeed(const MotionSpec& m) {
    double speed = 0.0;
    if (m.type == MotionSpec::Type::Velocity) speed = norm(m.velocity);
    for (std::size_t k = 1; k < m.times.size() && k < m.positions.size(); ++k) {
        const Vec3Spec& a = m.positions[k - 1];
        const Vec3Spec& b = m.positions[k];
        const double dt = m.times[k] - m.times[k - 1];
        if (dt > 0.0) speed = std::max(speed, norm({b[0] - a[0], b[1] - a[1], b[2] - a[2]}) / dt);
    }
    return speed;
}

/// π r √(ρ/G) / (0.1631 ν + 0.8766), G = Y / 2(1 + ν).
double rayleighTime(double radius, const MaterialSpec& m) {
    const double shear = m.youngsModulus / (2.0 * (1.0 + m.poissonRatio));
    return M_PI * radius * std::sqrt(m.density / shear) / (0.1631 * m.poissonRatio + 0.8766);
}

}  // namespace

double contactDuration(const PairLaw& law, double mEff, double rEff, double impactSpeed) {
    if (law.hertz()) {
        const double deltaMax = std::pow(
            15.0 * mEff * impactSpeed * impactSpeed / (16.0 * law.youngEff * std::sqrt(rEff)), 0.4);
        return kHertzDurationFactor * deltaMax / impactSpeed;
    }
    const double eta = law.absoluteDamping ? law.etaN : law.beta * std::sqrt(mEff * law.kn);
    const double radicand = law.kn / mEff - std::pow(eta / (2.0 * mEff), 2);
    if (radicand <= 0.0) return std::numeric_limits<double>::infinity();
    return M_PI / std::sqrt(radicand);
}

double hertzImpactSpeed(const Scenario& s) {
    if (s.contact.impactSpeed > 0.0) return s.contact.impactSpeed;
    const Vec3Spec& g = s.simulation.gravity;
    const double gNorm = norm(g);
    double height = 0.0;
    if (gNorm > 0.0)
        for (int a = 0; a < 3; ++a)
            height += std::abs(g[a] / gNorm) * (s.domain.max[a] - s.domain.min[a]);
    double insertion = 0.0;
    for (const InsertionSpec& ins : s.insertions)
        insertion = std::max(insertion, norm(ins.velocity));
    double wall = s.dieFill.enabled ? s.dieFill.shoeSpeed : 0.0;
    for (const WallSpec& w : s.walls) wall = std::max(wall, wallSpeed(w.motion));
    return insertion + std::sqrt(2.0 * gNorm * height) + wall;
}

TimeStepReport checkTimeStep(const Scenario& s, const ContactTable& table,
                             const std::function<void(const std::string&)>& warn) {
    TimeStepReport report;
    report.contactTime = std::numeric_limits<double>::infinity();
    const double v = hertzImpactSpeed(s);
    for (const InsertionSpec& ins : s.insertions) {
        const std::uint32_t a = table.materialIndex(ins.material, ins.where);
        const double d = smallestDiameter(ins.diameter);
        const double m = sphereMass(0.5 * d, s.materials[a].density);
        const char* kind = s.materials[a].coarseGrain != 1.0 ? "parcel" : "sphere";
        auto consider = [&](std::uint32_t b, double mEff, double rEff, const std::string& what) {
            const PairLaw& law = table.law(a, b);
            const double tc = contactDuration(law, mEff, rEff, v);
            if (law.hertz()) {
                report.impactSpeed = v;
                const double tr = rayleighTime(0.5 * d, s.materials[a]);
                if (report.rayleighTime == 0.0 || tr < report.rayleighTime)
                    report.rayleighTime = tr;
            }
            if (tc < report.contactTime) {
                report.contactTime = tc;
                report.pair =
                    law.hertz() ? fmt::format("{}, Hertz, impact at {:.3g} m/s", what, v) : what;
                report.smallestDiameter = d;
                report.normalStiffness = law.hertz() ? 0.0 : law.kn;
            }
        };
        for (const InsertionSpec& other : s.insertions) {
            const std::uint32_t b = table.materialIndex(other.material, other.where);
            const double dOther = std::min(d, smallestDiameter(other.diameter));
            const double mb = sphereMass(0.5 * dOther, s.materials[b].density);
            consider(b, m * mb / (m + mb), 0.5 * d * 0.5 * dOther / (0.5 * d + 0.5 * dOther),
                     fmt::format("{} {} of {:.4g} mm against {}", ins.material, kind, d * 1e3,
                                 other.material));
        }
        for (const WallSpec& w : s.walls)
            consider(table.materialIndex(w.material, w.where), m, 0.5 * d,
                     fmt::format("{} {} of {:.4g} mm against wall '{}'", ins.material, kind,
                                 d * 1e3, w.name));
    }
    const double dt = s.simulation.timeStep;
    const double tc = report.contactTime;
    const std::string stiffness = report.normalStiffness > 0.0
                                      ? fmt::format(", k_n = {:.4g} N/m", report.normalStiffness)
                                      : std::string();
    if (dt > tc / 5.0) {
        throw UsageError(
            fmt::format("{}: time step {:.4g} s is larger than t_c/5 = {:.4g} s (contact time "
                        "t_c = {:.4g} s of a {}{}); contacts would not be resolved",
                        s.simulation.whereTimeStep, dt, tc / 5.0, tc, report.pair, stiffness),
            fmt::format("set time_step ≤ {:.3g} (t_c/20 is recommended: {:.3g}), or {}", tc / 5.0,
                        tc / 20.0,
                        report.normalStiffness > 0.0
                            ? "lower normal_stiffness"
                            : "lower youngs_modulus, or give [contact] impact_speed if the run's "
                              "impacts are slower"));
    }
    if (dt > tc / 20.0 && warn)
        warn(
            fmt::format("{}: time step {:.4g} s is above t_c/20 = {:.4g} s (t_c = {:.4g} s, {}); "
                        "results may depend on the step",
                        s.simulation.whereTimeStep, dt, tc / 20.0, tc, report.pair));
    if (report.rayleighTime > 0.0 && dt > 0.4 * report.rayleighTime && warn)
        warn(
            fmt::format("{}: time step {:.4g} s is above 0.4 of the Rayleigh time t_R = {:.4g} s "
                        "of the smallest Hertz particle; 0.2–0.4 t_R is the usual bound",
                        s.simulation.whereTimeStep, dt, report.rayleighTime));
    return report;
}

}  // namespace sdfdem
