// The linear spring–dashpot contact law with Cundall–Strack tangential history, shared by
// particle–particle and particle–wall contacts (docs/solver.md, "Physics").
//
// Conventions: n is the unit normal pointing from the other body (particle j or the wall) into
// particle i; δ > 0 the overlap; v_rel the velocity of i relative to the other body at the
// contact point. The force returned acts on i; j receives its negative.
//
//   normal      F_n = (k_n δ − η_n v_n) n,             v_n = v_rel · n
//   damping     η_n = β √(m* k_n),  β = −2 ln e / √(π² + ln² e)   (restitution e, m* reduced mass)
//               or an absolute η_n given by the scenario
//   tangential  ξ ← ξ rotated into the current tangent plane (length kept),
//               ξ ← ξ + v_t Δt,   F_t = −k_t ξ − η_t v_t,   v_t = v_rel − v_n n
//   Coulomb     |F_t| ≤ μ |F_n|; when sliding, F_t is scaled to μ |F_n| and the spring is set
//               to the limit, ξ = −(F_t + η_t v_t) / k_t, so that it holds no stored energy
//               beyond what Coulomb allows
//   rolling     M_r = −μ_r R* |F_n| ω̂_rel (constant directional torque), R* = r_i r_j/(r_i+r_j)
//
// Why this law: the damped oscillator m* δ'' + η_n δ' + k_n δ = 0 leaves contact (δ = 0) after
// t_c = π/√(k_n/m* − (η_n/2m*)²) with its normal speed reduced by exactly e when η_n is chosen
// as above, so restitution is a material input rather than a tuning knob; t_c bounds the step.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "solver/engine/vec3.h"

namespace sdfdem {

/// Contact parameters of one pair of materials.
struct PairLaw {
    double kn = 0.0;  ///< N/m
    double kt = 0.0;  ///< N/m
    bool absoluteDamping = false;
    double beta = 0.0;        ///< restitution damping: η_n = β √(m* k_n), η_t = β √(m* k_t)
    double betaSqrtKn = 0.0;  ///< β √k_n and β √k_t, so that a contact takes one √m*
    double betaSqrtKt = 0.0;
    double etaN = 0.0;  ///< absolute damping, N s/m
    double etaT = 0.0;
    double mu = 0.0;           ///< sliding friction
    double muRoll = 0.0;       ///< rolling friction (dimensionless)
    double restitution = 1.0;  ///< for reports
    double coarseGrain = 1.0;  ///< λ of the pair; k_n, k_t (and absolute η) are scaled by it
};

/// β of the restitution coefficient e ∈ (0, 1]: β = −2 ln e / √(π² + ln² e).
inline double dampingRatioFactor(double e) {
    const double l = std::log(e);
    return -2.0 * l / std::sqrt(M_PI * M_PI + l * l);
}

struct ContactForce {
    Vec3 force;       ///< on particle i (normal + tangential)
    Vec3 tangential;  ///< the tangential part alone (its torque lever is the contact point)
    Vec3 rollTorque;  ///< rolling-resistance torque on i (j gets its negative)
    double normal;    ///< signed normal force magnitude, F_n · n
};

/// Evaluates the law and advances the tangential spring ξ by one time step.
/// @param law       the pair's parameters
/// @param mEff      reduced mass m* (the particle's mass for a wall)
/// @param n         unit normal into particle i
/// @param overlap   δ > 0
/// @param vRel      velocity of i relative to the other body at the contact point
/// @param omegaRel  ω_i − ω_j (ω_i for a wall)
/// @param rollRadius R* for rolling resistance
/// @param dt        time step
/// @param spring    ξ, updated in place
/// It is inlined into the force loops: called for every contact of every step, its result
/// is better kept in registers than returned through memory.
[[gnu::always_inline]] inline ContactForce springDashpot(const PairLaw& law, double mEff,
                                                         const Vec3& n, double overlap,
                                                         const Vec3& vRel, const Vec3& omegaRel,
                                                         double rollRadius, double dt,
                                                         Vec3& spring) {
    double etaN = law.etaN, etaT = law.etaT;
    if (!law.absoluteDamping) {
        // η = β √(m* k) = (β √k) √m*: one square root per contact instead of two.
        const double sqrtM = std::sqrt(mEff);
        etaN = law.betaSqrtKn * sqrtM;
        etaT = law.betaSqrtKt * sqrtM;
    }
    const double vn = vRel.dot(n);
    const double fn = law.kn * overlap - etaN * vn;
    const Vec3 vt = vRel - vn * n;

    // Keep the spring in the tangent plane as the contact rotates, with its length unchanged.
    const double springNorm2 = spring.squaredNorm();
    if (springNorm2 > 0.0) {
        spring -= spring.dot(n) * n;
        const double rotatedNorm2 = spring.squaredNorm();
        if (rotatedNorm2 > 0.0) spring *= std::sqrt(springNorm2 / rotatedNorm2);
    }
    spring += vt * dt;
    Vec3 ft = -law.kt * spring - etaT * vt;
    const double limit = law.mu * std::abs(fn);
    const double ftNorm2 = ft.squaredNorm();
    if (ftNorm2 > limit * limit) {
        // Sliding: Coulomb caps the force; the spring holds what the capped force implies.
        ft *= limit / std::sqrt(ftNorm2);
        if (law.kt > 0.0) spring = -(ft + etaT * vt) / law.kt;
    }
    ContactForce out;
    out.force = fn * n + ft;
    out.tangential = ft;
    out.normal = fn;
    out.rollTorque = Vec3::Zero();
    if (law.muRoll > 0.0) {
        const double w = omegaRel.norm();
        if (w > 0.0) out.rollTorque = (-law.muRoll * rollRadius * std::abs(fn) / w) * omegaRel;
    }
    return out;
}

}  // namespace sdfdem
