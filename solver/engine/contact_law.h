// The contact laws shared by particle–particle and particle–wall contacts (docs/solver.md,
// "Physics"): the linear spring–dashpot or Hertz–Mindlin in the normal direction, optional
// simplified-JKR cohesion, Cundall–Strack tangential history with a Coulomb cap, and rolling
// resistance.
//
// Conventions: n is the unit normal pointing from the other body (particle j or the wall) into
// particle i; δ > 0 the overlap; v_rel the velocity of i relative to the other body at the
// contact point. The force returned acts on i; j receives its negative.
//
//   linear      F_n = k_n δ − η_n v_n,             v_n = v_rel · n
//               η_n = β √(m* k_n),  β = −2 ln e / √(π² + ln² e)   (restitution e, m* reduced mass)
//               or an absolute η_n given by the scenario
//   Hertz       F_n = k_n δ − η_n v_n with, from the pair's effective moduli
//               1/Y* = (1−ν_i²)/Y_i + (1−ν_j²)/Y_j,  1/G* = 2(2−ν_i)(1+ν_i)/Y_i +
//               2(2−ν_j)(1+ν_j)/Y_j: k_n = 4/3 Y* √(R* δ)  (so k_n δ = 4/3 Y* √R* δ^{3/2}, Hertz
//               1882), k_t = 8 G* √(R* δ)    (Mindlin 1949, no-slip), η_n = √(5/6) β √(2 Y* √(R* δ)
//               m*),  η_t = √(5/6) β √(8 G* √(R* δ) m*) (the damping of Tsuji, Tanaka & Ishida 1992
//               in the form LIGGGHTS `hertz` and EDEM use); R* = r_i r_j / (r_i + r_j), r_i for a
//               wall
//   limitForce  F_n ← max(F_n, 0): the dashpot may not pull (a receding wall, a fast separation)
//   cohesion    F ← F − k_c A n (simplified JKR, LIGGGHTS `cohesion sjkr`): k_c in J/m³, A the
//               area of the overlap's circle, π a²; no force once the spheres part (δ ≤ 0)
//   JKR         on a Hertz pair with work of adhesion W (J/m²; Johnson, Kendall & Roberts 1971):
//               the contact radius a solves δ = a²/R* − √(2πW a / Y*), and
//               F_n = 4/3 Y* a³/R* − √(8πW Y* a³) − η_n v_n, with k_t, η_n, η_t of Hertz at
//               √(R* δ) → a. The contact forms when the spheres touch (δ = 0, a = (2πW
//               R*²/Y*)^{1/3}, F = −8/9 F_c) and holds past δ = 0 until δ = −δ_c = −3/4 (π² W²
//               R*/Y*²)^{1/3}, where it breaks at −5/9 F_c; the largest pull, F_c = 3/2 π W R*, is
//               the pull-off force. Coulomb and rolling see 4/3 Y* a³/R* − η_n v_n (the adhesion
//               left out, as with sjkr)
//   tangential  ξ ← ξ rotated into the current tangent plane (length kept),
//               ξ ← ξ + v_t Δt,   F_t = −k_t ξ − η_t v_t,   v_t = v_rel − v_n n
//   Coulomb     |F_t| ≤ μ |F_n|; when sliding, F_t is scaled to μ |F_n| and the spring is set
//               to the limit, ξ = −(F_t + η_t v_t) / k_t, so that it holds no stored energy
//               beyond what Coulomb allows
//   Mindlin     Hertz pairs take LIGGGHTS' `tangential history` instead (mindlinTangential):
//               ξ ← ξ + v_t Δt then projected into the tangent plane, and the spring force
//               k_t |ξ| alone is capped at μ |F_n| (no damping while sliding), so that a
//               Hertz run can be compared with LIGGGHTS' one to one
//   rolling     M_r = −μ_r R* |F_n| ω̂_rel (constant directional torque)
//
// Why these laws: the damped linear oscillator m* δ'' + η_n δ' + k_n δ = 0 leaves contact after
// t_c = π/√(k_n/m* − (η_n/2m*)²) with its normal speed reduced by exactly e, so restitution is a
// material input and t_c bounds the step. Hertz–Mindlin is what the codes die-fill engineers
// compare against use by default; its damping ∝ δ^{1/4} gives a restitution independent of the
// impact speed (the value from e is Tsuji's approximation: tests/contact_models_test.cpp
// measures it). limitForce acts on F_n before the Coulomb cap and rolling resistance read it;
// cohesion is added after, so that friction and rolling see the contact's elastic–dissipative
// F_n alone, as in LIGGGHTS (`cohesion sjkr`, tangential_reduce off by default).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "solver/engine/vec3.h"

namespace sdfdem {

/// What a pair's law does beyond the linear spring–dashpot, as bits (PairLaw::features), so
/// that the force loops test one byte to know that a batch of contacts is plain linear.
enum ContactFeature : std::uint8_t {
    kHertz = 1,       ///< Hertz–Mindlin normal and tangential stiffness and damping
    kLimitForce = 2,  ///< F_n clipped at zero before cohesion
    kCohesion = 4,    ///< simplified JKR, k_c > 0
    kJkr = 8,         ///< JKR adhesion on a Hertz pair; the contact outlives δ = 0
};

/// Contact parameters of one pair of materials.
struct PairLaw {
    std::uint8_t features = 0;  ///< ContactFeature bits; 0: the linear law alone
    double kn = 0.0;            ///< N/m (linear)
    double kt = 0.0;            ///< N/m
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
    // Hertz–Mindlin: k_n = hertzKn √(R* δ), k_t = hertzKt √(R* δ),
    // η_n = hertzEtaN √(m* √(R* δ)), η_t = hertzEtaT √(m* √(R* δ)).
    double youngEff = 0.0;   ///< Y*, Pa
    double shearEff = 0.0;   ///< G*, Pa
    double hertzKn = 0.0;    ///< 4/3 Y*
    double hertzKt = 0.0;    ///< 8 G*
    double hertzEtaN = 0.0;  ///< √(5/6) β √(2 Y*)
    double hertzEtaT = 0.0;  ///< √(5/6) β √(8 G*)
    double cohesion = 0.0;   ///< k_c, J/m³ (simplified JKR)
    // JKR: δ = a²/R* − jkrIndent √a, F = hertzKn a³/R* − jkrAdhesion a^{3/2},
    // δ_c = jkrBreak ∛R*.
    double workOfAdhesion = 0.0;  ///< W, J/m²
    double jkrIndent = 0.0;       ///< √(2πW / Y*)
    double jkrAdhesion = 0.0;     ///< √(8πW Y*)
    double jkrBreak = 0.0;        ///< 3/4 (π² W² / Y*²)^{1/3}

    bool hertz() const { return features & kHertz; }
};

/// Whether a JKR contact still holds at overlap δ (it may be negative): δ > −δ_c(R*).
inline bool jkrHolds(const PairLaw& law, double rEff, double overlap) {
    return overlap > -law.jkrBreak * std::cbrt(rEff);
}

/// The JKR contact radius a at overlap δ ≥ −δ_c: the largest root of δ = a²/R* − c √a, c =
/// jkrIndent. In s = √a it is the largest root of the convex f(s) = s⁴/R* − c s − δ; Newton's
/// method from an s₀ right of it, s₀ = (R* max(δ, 0))^{1/4} + (c R*)^{1/3} (f(s₀) ≥ 0), falls
/// onto it monotonically. It stops at f's minimum s* = (c R*/4)^{1/3}, the break point, when
/// rounding leaves δ just below it.
inline double jkrContactRadius(const PairLaw& law, double rEff, double overlap) {
    const double c = law.jkrIndent;
    const double sMin = std::cbrt(0.25 * c * rEff);
    double s = std::sqrt(std::sqrt(rEff * std::max(overlap, 0.0))) + std::cbrt(c * rEff);
    for (int k = 0; k < 100; ++k) {
        const double s3 = s * s * s;
        const double f = s3 * s / rEff - c * s - overlap;
        const double next = s - f / (4.0 * s3 / rEff - c);
        if (!(next > sMin)) return sMin * sMin;
        if (!(next < s)) break;  // converged: rounding stops the monotone descent
        s = next;
    }
    return s * s;
}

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

/// The tangential force of Hertz–Mindlin pairs, as LIGGGHTS `tangential history` computes it,
/// so that the two codes' Hertz runs can be compared one to one: ξ ← ξ + v_t Δt, then ξ
/// projected into the tangent plane; the spring force −k_t ξ alone is tested against the
/// Coulomb limit: above it F_t = μ|F_n| along −ξ and ξ = −F_t / k_t, below it the damping is
/// added, F_t = −k_t ξ − η_t v_t.
[[gnu::always_inline]] inline Vec3 mindlinTangential(double kt, double etaT, double limit,
                                                     const Vec3& n, const Vec3& vt, double dt,
                                                     Vec3& spring) {
    spring += vt * dt;
    spring -= spring.dot(n) * n;
    const Vec3 springForce = -kt * spring;
    const double springForceNorm2 = springForce.squaredNorm();
    if (springForceNorm2 > limit * limit) {
        const Vec3 ft = springForce * (limit / std::sqrt(springForceNorm2));
        spring = -ft / kt;
        return ft;
    }
    return springForce - etaT * vt;
}

/// The contact's forces from F_n and F_t, with the rolling torque M_r = −μ_r R* |F_n| ω̂_rel.
/// `fnTotal` is F_n with cohesion; `fn` without, as the rolling torque sees it.
[[gnu::always_inline]] inline ContactForce finish(const PairLaw& law, double fn, double fnTotal,
                                                  const Vec3& n, const Vec3& ft,
                                                  const Vec3& omegaRel, double rEff) {
    ContactForce out;
    out.force = fnTotal * n + ft;
    out.tangential = ft;
    out.normal = fnTotal;
    out.rollTorque = Vec3::Zero();
    if (law.muRoll > 0.0) {
        const double w = omegaRel.norm();
        if (w > 0.0) out.rollTorque = (-law.muRoll * rEff * std::abs(fn) / w) * omegaRel;
    }
    return out;
}

/// JKR on a Hertz pair (the header's "JKR"): the contact radius a from δ, the Hertz stiffness
/// and damping at a, the adhesion −√(8πW Y* a³) added after the Coulomb cap reads F_n.
[[gnu::always_inline]] inline ContactForce jkrContact(const PairLaw& law, double mEff,
                                                      const Vec3& n, double overlap,
                                                      const Vec3& vRel, const Vec3& omegaRel,
                                                      double rEff, double dt, Vec3& spring) {
    const double a = jkrContactRadius(law, rEff, overlap);
    const double sqrtMA = std::sqrt(mEff * a);
    const double vn = vRel.dot(n);
    double fn = law.hertzKn * (a * a * a) / rEff - law.hertzEtaN * sqrtMA * vn;
    if ((law.features & kLimitForce) && fn < 0.0) fn = 0.0;
    const double fnTotal = fn - law.jkrAdhesion * (a * std::sqrt(a));
    const Vec3 vt = vRel - vn * n;
    const Vec3 ft = mindlinTangential(law.hertzKt * a, law.hertzEtaT * sqrtMA,
                                      law.mu * std::abs(fn), n, vt, dt, spring);
    return finish(law, fn, fnTotal, n, ft, omegaRel, rEff);
}

/// Evaluates the law and advances the tangential spring ξ by one time step.
/// @param law        the pair's parameters
/// @param mEff       reduced mass m* (the particle's mass for a wall)
/// @param n          unit normal into particle i
/// @param overlap    δ > 0 (JKR: δ > −δ_c, for a contact that formed at δ > 0)
/// @param vRel       velocity of i relative to the other body at the contact point
/// @param omegaRel   ω_i − ω_j (ω_i for a wall)
/// @param rEff       R* = r_i r_j / (r_i + r_j) (r_i for a wall): Hertz and rolling resistance
/// @param areaOverPi a², the squared radius of the overlap's circle (cohesion)
/// @param dt         time step
/// @param spring     ξ, updated in place
/// It is inlined into the force loops: called for every contact of every step, its result
/// is better kept in registers than returned through memory.
/// Example (a sphere of radius r on a wall): a² = δ (2r − δ),
///   ContactForce f = evaluateContact(law, m, n, δ, v, ω, r, δ * (2 * r − δ), dt, spring);
[[gnu::always_inline]] inline ContactForce evaluateContact(const PairLaw& law, double mEff,
                                                           const Vec3& n, double overlap,
                                                           const Vec3& vRel, const Vec3& omegaRel,
                                                           double rEff, double areaOverPi,
                                                           double dt, Vec3& spring) {
    if (law.features & kJkr)
        return jkrContact(law, mEff, n, overlap, vRel, omegaRel, rEff, dt, spring);
    double kn = law.kn, kt = law.kt, etaN = law.etaN, etaT = law.etaT;
    if (law.hertz()) {
        // k ∝ √(R* δ) and η ∝ √(m* √(R* δ)): two square roots for the four coefficients.
        const double root = std::sqrt(rEff * overlap);
        kn = law.hertzKn * root;
        kt = law.hertzKt * root;
        const double sqrtMRoot = std::sqrt(mEff * root);
        etaN = law.hertzEtaN * sqrtMRoot;
        etaT = law.hertzEtaT * sqrtMRoot;
    } else if (!law.absoluteDamping) {
        // η = β √(m* k) = (β √k) √m*: one square root per contact instead of two.
        const double sqrtM = std::sqrt(mEff);
        etaN = law.betaSqrtKn * sqrtM;
        etaT = law.betaSqrtKt * sqrtM;
    }
    const double vn = vRel.dot(n);
    double fn = kn * overlap - etaN * vn;
    if ((law.features & kLimitForce) && fn < 0.0) fn = 0.0;
    // Cohesion pulls along n; the Coulomb cap and the rolling torque see F_n without it (as
    // LIGGGHTS `cohesion sjkr` with its default tangential_reduce off).
    const double fnTotal =
        (law.features & kCohesion) ? fn - law.cohesion * (M_PI * areaOverPi) : fn;
    const Vec3 vt = vRel - vn * n;
    if (law.hertz()) {
        const Vec3 ft = mindlinTangential(kt, etaT, law.mu * std::abs(fn), n, vt, dt, spring);
        return finish(law, fn, fnTotal, n, ft, omegaRel, rEff);
    }

    // Keep the spring in the tangent plane as the contact rotates, with its length unchanged.
    const double springNorm2 = spring.squaredNorm();
    if (springNorm2 > 0.0) {
        spring -= spring.dot(n) * n;
        const double rotatedNorm2 = spring.squaredNorm();
        if (rotatedNorm2 > 0.0) spring *= std::sqrt(springNorm2 / rotatedNorm2);
    }
    spring += vt * dt;
    Vec3 ft = -kt * spring - etaT * vt;
    const double limit = law.mu * std::abs(fn);
    const double ftNorm2 = ft.squaredNorm();
    if (ftNorm2 > limit * limit) {
        // Sliding: Coulomb caps the force; the spring holds what the capped force implies.
        ft *= limit / std::sqrt(ftNorm2);
        if (kt > 0.0) spring = -(ft + etaT * vt) / kt;
    }
    return finish(law, fn, fnTotal, n, ft, omegaRel, rEff);
}

}  // namespace sdfdem
