#include "solver/engine/time_step_check.h"

#include <cmath>
#include <functional>
#include <limits>

#include <fmt/format.h>

#include "core/error.h"
#include "solver/engine/insertion.h"
#include "solver/engine/particles.h"

namespace sdfdem {

double contactDuration(const PairLaw& law, double mEff) {
    const double eta = law.absoluteDamping ? law.etaN : law.beta * std::sqrt(mEff * law.kn);
    const double radicand = law.kn / mEff - std::pow(eta / (2.0 * mEff), 2);
    if (radicand <= 0.0) return std::numeric_limits<double>::infinity();
    return M_PI / std::sqrt(radicand);
}

TimeStepReport checkTimeStep(const Scenario& s, const ContactTable& table,
                             const std::function<void(const std::string&)>& warn) {
    TimeStepReport report;
    report.contactTime = std::numeric_limits<double>::infinity();
    for (const InsertionSpec& ins : s.insertions) {
        const std::uint32_t a = table.materialIndex(ins.material, ins.where);
        const double d = smallestDiameter(ins.diameter);
        const double m = sphereMass(0.5 * d, s.materials[a].density);
        const char* kind = s.materials[a].coarseGrain != 1.0 ? "parcel" : "sphere";
        auto consider = [&](std::uint32_t b, double mEff, const std::string& what) {
            const double tc = contactDuration(table.law(a, b), mEff);
            if (tc < report.contactTime) {
                report.contactTime = tc;
                report.pair = what;
                report.smallestDiameter = d;
                report.normalStiffness = table.law(a, b).kn;
            }
        };
        for (const InsertionSpec& other : s.insertions) {
            const std::uint32_t b = table.materialIndex(other.material, other.where);
            const double mb = sphereMass(0.5 * std::min(d, smallestDiameter(other.diameter)),
                                         s.materials[b].density);
            consider(b, m * mb / (m + mb),
                     fmt::format("{} {} of {:.4g} mm against {}", ins.material, kind, d * 1e3,
                                 other.material));
        }
        for (const WallSpec& w : s.walls)
            consider(table.materialIndex(w.material, w.where), m,
                     fmt::format("{} {} of {:.4g} mm against wall '{}'", ins.material, kind,
                                 d * 1e3, w.name));
    }
    const double dt = s.simulation.timeStep;
    const double tc = report.contactTime;
    if (dt > tc / 5.0) {
        throw UsageError(
            fmt::format("{}: time step {:.4g} s is larger than t_c/5 = {:.4g} s (contact time "
                        "t_c = {:.4g} s of a {}, k_n = {:.4g} N/m); contacts would not be "
                        "resolved",
                        s.simulation.whereTimeStep, dt, tc / 5.0, tc, report.pair,
                        report.normalStiffness),
            fmt::format("set time_step ≤ {:.3g} (t_c/20 is recommended: {:.3g}), or lower "
                        "normal_stiffness",
                        tc / 5.0, tc / 20.0));
    }
    if (dt > tc / 20.0 && warn)
        warn(
            fmt::format("{}: time step {:.4g} s is above t_c/20 = {:.4g} s (t_c = {:.4g} s, {}); "
                        "results may depend on the step",
                        s.simulation.whereTimeStep, dt, tc / 20.0, tc, report.pair));
    return report;
}

}  // namespace sdfdem
