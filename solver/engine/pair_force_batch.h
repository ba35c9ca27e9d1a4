// The contact law of contact_law.h (evaluateContact) for several touching particle pairs at
// once, one pair per SIMD lane (std::experimental::simd, shipped with GCC's standard library).
//
// Why: one contact is a long chain of dependent operations — √|d|, 1/|d|, the spring's rotation
// into the tangent plane (a ÷ and a √), the Coulomb cap (a √ and a ÷) — and the divide/root
// unit is the bottleneck of the pair loop. In lanes, kPairLanes contacts share each of those
// instructions (4 with AVX2, two 2-wide halves with the SSE2 baseline), and each `if` of the
// scalar law becomes a per-lane select; what no lane needs (the restitution damping's √m*
// with absolute damping, the Coulomb cap when nothing slides, rolling resistance when μ_r = 0)
// is skipped for the whole batch. So are Hertz–Mindlin, limitForce and cohesion when no lane's
// law has them (PairLaw::features): a batch of linear contacts runs the linear law's
// instructions only, and a batch of Hertz contacts skips the linear law's damping and
// tangential spring, which Hertz–Mindlin replaces.
//
// Every lane performs exactly the IEEE operations of evaluateContact() and of the pair geometry
// in the same order, and the solver is compiled with -ffp-contract=off (no fused multiply–add
// contraction), so a batched contact is bit for bit the scalar one on any SIMD width
// (tests/pair_force_batch_test.cpp checks this against evaluateContact()).
//
// Example (simulation.cpp fills lanes as it finds touching pairs):
//   PairBatch batch;
//   for each touching pair k of the batch: batch.set(k, x_i − x_j, r_i, r_j, …, &law);
//   batch.padFrom(count);
//   PairBatchResult r;
//   pairForceBatch(batch, dt, r);   // r.fx[k] … is the force on i; r.sx[k] … the new spring
#pragma once

#include <cstdint>
#include <experimental/simd>

#include <Eigen/Geometry>

#include "solver/engine/contact_law.h"

namespace sdfdem {

constexpr int kPairLanes = 4;

/// The inputs of kPairLanes touching pairs (i, j), struct-of-arrays.
struct PairBatch {
    alignas(32) double dx[kPairLanes], dy[kPairLanes], dz[kPairLanes];     ///< x_i − x_j, m
    alignas(32) double ri[kPairLanes], rj[kPairLanes];                     ///< radii, m
    alignas(32) double dvx[kPairLanes], dvy[kPairLanes], dvz[kPairLanes];  ///< v_i − v_j, m/s
    alignas(32) double wix[kPairLanes], wiy[kPairLanes], wiz[kPairLanes];  ///< ω_i, rad/s
    alignas(32) double wjx[kPairLanes], wjy[kPairLanes], wjz[kPairLanes];  ///< ω_j, rad/s
    alignas(32) double sx[kPairLanes], sy[kPairLanes], sz[kPairLanes];     ///< spring ξ, m
    alignas(32) double invMassSum[kPairLanes];                             ///< 1/m_i + 1/m_j, 1/kg
    const PairLaw* law[kPairLanes];

    /// Fills lane k.
    void set(int k, const Vec3& d, double rI, double rJ, const Vec3& dv, const Vec3& wI,
             const Vec3& wJ, const Vec3& spring, double invMassI, double invMassJ,
             const PairLaw* pairLaw) {
        dx[k] = d.x(), dy[k] = d.y(), dz[k] = d.z();
        ri[k] = rI, rj[k] = rJ;
        dvx[k] = dv.x(), dvy[k] = dv.y(), dvz[k] = dv.z();
        wix[k] = wI.x(), wiy[k] = wI.y(), wiz[k] = wI.z();
        wjx[k] = wJ.x(), wjy[k] = wJ.y(), wjz[k] = wJ.z();
        sx[k] = spring.x(), sy[k] = spring.y(), sz[k] = spring.z();
        invMassSum[k] = invMassI + invMassJ;
        law[k] = pairLaw;
    }

    /// Copies lane 0 into lanes count … kPairLanes − 1, so that a partial batch computes on
    /// real numbers (whose results are ignored).
    void padFrom(int count) {
        for (int k = count; k < kPairLanes; ++k) {
            dx[k] = dx[0], dy[k] = dy[0], dz[k] = dz[0], ri[k] = ri[0], rj[k] = rj[0];
            dvx[k] = dvx[0], dvy[k] = dvy[0], dvz[k] = dvz[0];
            wix[k] = wix[0], wiy[k] = wiy[0], wiz[k] = wiz[0];
            wjx[k] = wjx[0], wjy[k] = wjy[0], wjz[k] = wjz[0];
            sx[k] = sx[0], sy[k] = sy[0], sz[k] = sz[0], invMassSum[k] = invMassSum[0];
            law[k] = law[0];
        }
    }
};

/// Per lane: the force on i (j gets −f), the torques on i and j, the advanced spring, and the
/// overlap δ with δ / min(r_i, r_j).
struct PairBatchResult {
    alignas(32) double fx[kPairLanes], fy[kPairLanes], fz[kPairLanes];
    alignas(32) double tix[kPairLanes], tiy[kPairLanes], tiz[kPairLanes];
    alignas(32) double tjx[kPairLanes], tjy[kPairLanes], tjz[kPairLanes];
    alignas(32) double sx[kPairLanes], sy[kPairLanes], sz[kPairLanes];
    alignas(32) double overlap[kPairLanes], overlapRatio[kPairLanes];
};

using PairLanes = std::experimental::fixed_size_simd<double, kPairLanes>;
using PairMask = PairLanes::mask_type;

/// The batch's laws lane by lane: a parameter broadcast when every lane has the same law (one
/// material: always), and the lanes whose law has a feature.
struct LaneLaws {
    const PairBatch& in;
    bool one;
    PairLanes operator()(double PairLaw::*field) const {
        return one ? PairLanes(in.law[0]->*field)
                   : PairLanes([&](auto k) { return in.law[static_cast<int>(k)]->*field; });
    }
    PairMask with(std::uint8_t feature) const {
        return PairLanes([&](auto k) {
                   return (in.law[static_cast<int>(k)]->features & feature) ? 1.0 : 0.0;
               }) != 0.0;
    }
};

/// Hertz–Mindlin in the lanes whose law has it (contact_law.h): k_n = 4/3 Y* √(R* δ),
/// k_t = 8 G* √(R* δ), η_n and η_t = √(5/6) β √({2 Y*, 8 G*} m* √(R* δ)).
[[gnu::always_inline]] inline void hertzLanes(const LaneLaws& laws, const PairLanes& invMassSum,
                                              const PairLanes& ri, const PairLanes& rj,
                                              const PairLanes& overlap, PairLanes& kn,
                                              PairLanes& kt, PairLanes& etaN, PairLanes& etaT) {
    using std::experimental::where;
    const PairMask hertz = laws.with(kHertz);
    const PairLanes rEff = ri * rj / (ri + rj);
    const PairLanes root = std::experimental::sqrt(rEff * overlap);
    where(hertz, kn) = laws(&PairLaw::hertzKn) * root;
    where(hertz, kt) = laws(&PairLaw::hertzKt) * root;
    const PairLanes sqrtMRoot = std::experimental::sqrt(1.0 / invMassSum * root);
    where(hertz, etaN) = laws(&PairLaw::hertzEtaN) * sqrtMRoot;
    where(hertz, etaT) = laws(&PairLaw::hertzEtaT) * sqrtMRoot;
}

/// limitForce on F_n, then F_n with cohesion −k_c π a² (returned; F_n itself, which the
/// Coulomb cap and rolling see, is left without), in the lanes whose law has them. The overlap
/// circle of spheres at distance d has a² = δ (d + r_i − r_j)(d − r_i + r_j)(d + r_i + r_j)/4d².
[[gnu::always_inline]] inline PairLanes clipAndCohesionLanes(
    const LaneLaws& laws, std::uint8_t features, const PairLanes& ri, const PairLanes& rj,
    const PairLanes& dist2, const PairLanes& dist, const PairLanes& overlap, PairLanes& fn) {
    using std::experimental::where;
    if (features & kLimitForce) where(laws.with(kLimitForce) && fn < 0.0, fn) = 0.0;
    PairLanes fnTotal = fn;
    if (features & kCohesion) {
        const PairLanes areaOverPi =
            overlap * (dist + ri - rj) * (dist - ri + rj) * (dist + (ri + rj)) / (4.0 * dist2);
        where(laws.with(kCohesion), fnTotal) = fn - laws(&PairLaw::cohesion) * (M_PI * areaOverPi);
    }
    return fnTotal;
}

/// A vector per lane.
struct Lanes3 {
    PairLanes x, y, z;
};

/// mindlinTangential() of contact_law.h (LIGGGHTS' `tangential history`) in the lanes `hertz`,
/// from the spring ξ₀ the pairs brought: their new spring and F_t replace `spring` and `ft`.
[[gnu::always_inline]] inline void mindlinLanes(const PairMask& hertz, const PairLanes& kt,
                                                const PairLanes& etaT, const PairLanes& limit,
                                                const Lanes3& n, const Lanes3& vt, double dt,
                                                Lanes3 xi, Lanes3& spring, Lanes3& ft) {
    using std::experimental::where;
    xi.x = xi.x + vt.x * dt;
    xi.y = xi.y + vt.y * dt;
    xi.z = xi.z + vt.z * dt;
    const PairLanes along = xi.x * n.x + xi.y * n.y + xi.z * n.z;
    xi.x = xi.x - along * n.x;
    xi.y = xi.y - along * n.y;
    xi.z = xi.z - along * n.z;
    const PairLanes minusKt = -kt;
    const Lanes3 fs{minusKt * xi.x, minusKt * xi.y, minusKt * xi.z};
    const PairLanes fsNorm2 = fs.x * fs.x + fs.y * fs.y + fs.z * fs.z;
    const PairMask slide = fsNorm2 > limit * limit;
    // Sticking: the spring force and the damping; sliding: the spring force capped at μ|F_n|,
    // the spring holding it (no damping).
    Lanes3 f{fs.x - etaT * vt.x, fs.y - etaT * vt.y, fs.z - etaT * vt.z};
    if (std::experimental::any_of(hertz && slide)) {
        const PairLanes cap = limit / std::experimental::sqrt(fsNorm2);
        where(slide, f.x) = fs.x * cap;
        where(slide, f.y) = fs.y * cap;
        where(slide, f.z) = fs.z * cap;
        where(slide, xi.x) = -f.x / kt;
        where(slide, xi.y) = -f.y / kt;
        where(slide, xi.z) = -f.z / kt;
    }
    where(hertz, spring.x) = xi.x;
    where(hertz, spring.y) = xi.y;
    where(hertz, spring.z) = xi.z;
    where(hertz, ft.x) = f.x;
    where(hertz, ft.y) = f.y;
    where(hertz, ft.z) = f.z;
}

/// The linear law's tangential force in every lane (evaluateContact's linear branch): the
/// spring ξ (`xi`, the pairs' on entry) rotated into the tangent plane with its length kept,
/// then ξ ← ξ + v_t Δt; F_t = −k_t ξ − η_t v_t, capped at `limit` = μ |F_n|, the spring then
/// holding the capped force. The new spring and F_t replace `xi` and `ft`.
[[gnu::always_inline]] inline void linearTangentialLanes(const Lanes3& n, const Lanes3& vt,
                                                         const PairLanes& kt, const PairLanes& etaT,
                                                         const PairLanes& limit, double dt,
                                                         Lanes3& xi, Lanes3& ft) {
    namespace stdx = std::experimental;
    using stdx::where;
    const PairLanes springNorm2 = xi.x * xi.x + xi.y * xi.y + xi.z * xi.z;
    const PairMask rotate = springNorm2 > 0.0;
    if (stdx::any_of(rotate)) {
        const PairLanes along = xi.x * n.x + xi.y * n.y + xi.z * n.z;
        const PairLanes rx = xi.x - along * n.x, ry = xi.y - along * n.y, rz = xi.z - along * n.z;
        const PairLanes rotatedNorm2 = rx * rx + ry * ry + rz * rz;
        where(rotate, xi.x) = rx;
        where(rotate, xi.y) = ry;
        where(rotate, xi.z) = rz;
        const PairMask rescale = rotate && rotatedNorm2 > 0.0;
        const PairLanes factor = stdx::sqrt(springNorm2 / rotatedNorm2);
        where(rescale, xi.x) = xi.x * factor;
        where(rescale, xi.y) = xi.y * factor;
        where(rescale, xi.z) = xi.z * factor;
    }
    xi.x = xi.x + vt.x * dt;
    xi.y = xi.y + vt.y * dt;
    xi.z = xi.z + vt.z * dt;
    const PairLanes minusKt = -kt;
    ft.x = minusKt * xi.x - etaT * vt.x;
    ft.y = minusKt * xi.y - etaT * vt.y;
    ft.z = minusKt * xi.z - etaT * vt.z;
    const PairLanes ftNorm2 = ft.x * ft.x + ft.y * ft.y + ft.z * ft.z;
    const PairMask slide = ftNorm2 > limit * limit;
    if (stdx::any_of(slide)) {
        const PairLanes cap = limit / stdx::sqrt(ftNorm2);
        where(slide, ft.x) = ft.x * cap;
        where(slide, ft.y) = ft.y * cap;
        where(slide, ft.z) = ft.z * cap;
        const PairMask reset = slide && kt > 0.0;
        where(reset, xi.x) = -(ft.x + etaT * vt.x) / kt;
        where(reset, xi.y) = -(ft.y + etaT * vt.y) / kt;
        where(reset, xi.z) = -(ft.z + etaT * vt.z) / kt;
    }
}

/// A JKR lane, computed alone: jkrContact()'s Newton iteration for the contact radius runs a
/// different number of steps in each lane, and JKR contacts are few (the cohesive pairs that
/// touch). It takes the lane's geometry (n, v_rel at the contact point) from the vector code,
/// so that its result is the scalar law's on the same numbers.
inline void jkrLane(const PairBatch& in, int k, double dt, const Vec3& n, const Vec3& vRel,
                    PairBatchResult& out) {
    const double ri = in.ri[k], rj = in.rj[k];
    const double overlap = out.overlap[k];
    const Vec3 wi(in.wix[k], in.wiy[k], in.wiz[k]), wj(in.wjx[k], in.wjy[k], in.wjz[k]);
    Vec3 spring(in.sx[k], in.sy[k], in.sz[k]);
    const ContactForce cf = jkrContact(*in.law[k], 1.0 / in.invMassSum[k], n, overlap, vRel,
                                       wi - wj, ri * rj / (ri + rj), dt, spring);
    const Vec3 nxft = n.cross(cf.tangential);
    const Vec3 ti = -(ri - 0.5 * overlap) * nxft + cf.rollTorque;
    const Vec3 tj = -(rj - 0.5 * overlap) * nxft - cf.rollTorque;
    out.fx[k] = cf.force.x(), out.fy[k] = cf.force.y(), out.fz[k] = cf.force.z();
    out.tix[k] = ti.x(), out.tiy[k] = ti.y(), out.tiz[k] = ti.z();
    out.tjx[k] = tj.x(), out.tjy[k] = tj.y(), out.tjz[k] = tj.z();
    out.sx[k] = spring.x(), out.sy[k] = spring.y(), out.sz[k] = spring.z();
}

/// Evaluates the batch's kPairLanes contacts (all must touch, |d| < r_i + r_j, or be JKR
/// contacts that still hold, jkrHolds()).
/// @param in   the pairs, every lane filled (padFrom for a partial batch)
/// @param dt   time step, s
/// @param out  per-lane results
// flatten: the simd operations are small functions that -O2 would otherwise call.
[[gnu::flatten]] inline void pairForceBatch(const PairBatch& in, double dt, PairBatchResult& out) {
    namespace stdx = std::experimental;
    using Lanes = stdx::fixed_size_simd<double, kPairLanes>;
    using stdx::sqrt;
    using stdx::where;
    constexpr auto aligned = stdx::vector_aligned;
    auto load = [&](const double* p) { return Lanes(p, aligned); };

    // n = d / |d|, δ = r_i + r_j − |d|, lever arms a = r − δ/2 to the middle of the overlap
    const Lanes dx = load(in.dx), dy = load(in.dy), dz = load(in.dz);
    const Lanes ri = load(in.ri), rj = load(in.rj);
    const Lanes reach = ri + rj;
    const Lanes dist2 = dx * dx + dy * dy + dz * dz;
    const Lanes dist = sqrt(dist2);
    const Lanes inv = 1.0 / dist;
    const Lanes nx = dx * inv, ny = dy * inv, nz = dz * inv;
    const Lanes overlap = reach - dist;
    const Lanes ai = ri - 0.5 * overlap, aj = rj - 0.5 * overlap;

    // v_rel = v_i − v_j − (a_i ω_i + a_j ω_j) × n
    const Lanes wix = load(in.wix), wiy = load(in.wiy), wiz = load(in.wiz);
    const Lanes wjx = load(in.wjx), wjy = load(in.wjy), wjz = load(in.wjz);
    const Lanes sx = ai * wix + aj * wjx, sy = ai * wiy + aj * wjy, sz = ai * wiz + aj * wjz;
    const Lanes cx = sy * nz - sz * ny, cy = sz * nx - sx * nz, cz = sx * ny - sy * nx;
    const Lanes vx = load(in.dvx) - cx, vy = load(in.dvy) - cy, vz = load(in.dvz) - cz;

    // The pair's law, broadcast when every lane has the same one (one material: always).
    bool oneLaw = true;
    for (int k = 1; k < kPairLanes; ++k) oneLaw = oneLaw && in.law[k] == in.law[0];
    const LaneLaws laws{in, oneLaw};
    Lanes kn = laws(&PairLaw::kn), kt = laws(&PairLaw::kt);
    const Lanes mu = laws(&PairLaw::mu), muRoll = laws(&PairLaw::muRoll);
    std::uint8_t features = in.law[0]->features;
    if (!oneLaw)
        for (int k = 1; k < kPairLanes; ++k) features |= in.law[k]->features;
    const auto absolute = Lanes([&](auto k) {
                              return in.law[static_cast<int>(k)]->absoluteDamping ? 1.0 : 0.0;
                          }) != 0.0;

    // A batch of Hertz pairs only (one Hertz material: always) skips what Hertz–Mindlin
    // replaces in every lane: the linear law's damping and its tangential spring. Skipping
    // changes no bit: those lanes' values are overwritten below.
    const bool allHertz = (features & kHertz) && (oneLaw || stdx::all_of(laws.with(kHertz)));

    // η = β √(m* k) with m* = 1 / (1/m_i + 1/m_j), or the scenario's absolute η.
    Lanes etaN = laws(&PairLaw::etaN), etaT = laws(&PairLaw::etaT);
    if (!allHertz && !stdx::all_of(absolute)) {
        const Lanes sqrtM = sqrt(1.0 / load(in.invMassSum));
        where(!absolute, etaN) = laws(&PairLaw::betaSqrtKn) * sqrtM;
        where(!absolute, etaT) = laws(&PairLaw::betaSqrtKt) * sqrtM;
    }

    if (features & kHertz)
        hertzLanes(laws, load(in.invMassSum), ri, rj, overlap, kn, kt, etaN, etaT);

    // F_n = k_n δ − η_n v_n,  v_t = v_rel − v_n n
    const Lanes vn = vx * nx + vy * ny + vz * nz;
    Lanes fn = kn * overlap - etaN * vn;
    const Lanes fnTotal = clipAndCohesionLanes(laws, features, ri, rj, dist2, dist, overlap, fn);
    const Lanes vtx = vx - vn * nx, vty = vy - vn * ny, vtz = vz - vn * nz;

    // The tangential force: the linear law's, and Mindlin's in the Hertz lanes.
    const Lanes limit = mu * stdx::abs(fn);
    Lanes3 spring{load(in.sx), load(in.sy), load(in.sz)}, ft{0.0, 0.0, 0.0};
    if (!allHertz)
        linearTangentialLanes({nx, ny, nz}, {vtx, vty, vtz}, kt, etaT, limit, dt, spring, ft);
    if (features & kHertz)
        mindlinLanes(laws.with(kHertz), kt, etaT, limit, {nx, ny, nz}, {vtx, vty, vtz}, dt,
                     {load(in.sx), load(in.sy), load(in.sz)}, spring, ft);
    const Lanes xix = spring.x, xiy = spring.y, xiz = spring.z;
    const Lanes ftx = ft.x, fty = ft.y, ftz = ft.z;

    // Rolling resistance M_r = −μ_r R* |F_n| ω̂_rel, R* = r_i r_j / (r_i + r_j)
    Lanes mrx = 0.0, mry = 0.0, mrz = 0.0;
    if (stdx::any_of(muRoll > 0.0)) {
        const Lanes wrx = wix - wjx, wry = wiy - wjy, wrz = wiz - wjz;
        const Lanes wNorm = sqrt(wrx * wrx + wry * wry + wrz * wrz);
        const auto roll = muRoll > 0.0 && wNorm > 0.0;
        const Lanes rEff = ri * rj / reach;
        const Lanes scale = -muRoll * rEff * stdx::abs(fn) / wNorm;
        where(roll, mrx) = scale * wrx;
        where(roll, mry) = scale * wry;
        where(roll, mrz) = scale * wrz;
    }

    // F = F_n n + F_t on i, −F on j. The torques are taken about each centre at the contact
    // point c: T_i = (c − x_i) × F_t + M_r with c − x_i = −a_i n, and
    // T_j = (c − x_j) × (−F_t) − M_r with c − x_j = a_j n, i.e. −a_j n × F_t − M_r.
    const Lanes fx = fnTotal * nx + ftx, fy = fnTotal * ny + fty, fz = fnTotal * nz + ftz;
    const Lanes qx = ny * ftz - nz * fty, qy = nz * ftx - nx * ftz, qz = nx * fty - ny * ftx;
    const Lanes mai = -ai, maj = -aj;
    fx.copy_to(out.fx, aligned);
    fy.copy_to(out.fy, aligned);
    fz.copy_to(out.fz, aligned);
    (mai * qx + mrx).copy_to(out.tix, aligned);
    (mai * qy + mry).copy_to(out.tiy, aligned);
    (mai * qz + mrz).copy_to(out.tiz, aligned);
    (maj * qx - mrx).copy_to(out.tjx, aligned);
    (maj * qy - mry).copy_to(out.tjy, aligned);
    (maj * qz - mrz).copy_to(out.tjz, aligned);
    xix.copy_to(out.sx, aligned);
    xiy.copy_to(out.sy, aligned);
    xiz.copy_to(out.sz, aligned);
    overlap.copy_to(out.overlap, aligned);
    (overlap / stdx::min(ri, rj)).copy_to(out.overlapRatio, aligned);

    // JKR lanes: what the vector code computed for them (Hertz at a negative δ) is replaced.
    if (features & kJkr) {
        alignas(32) double n3[3][kPairLanes], v3[3][kPairLanes];
        nx.copy_to(n3[0], aligned), ny.copy_to(n3[1], aligned), nz.copy_to(n3[2], aligned);
        vx.copy_to(v3[0], aligned), vy.copy_to(v3[1], aligned), vz.copy_to(v3[2], aligned);
        for (int k = 0; k < kPairLanes; ++k)
            if (in.law[k]->features & kJkr)
                jkrLane(in, k, dt, Vec3(n3[0][k], n3[1][k], n3[2][k]),
                        Vec3(v3[0][k], v3[1][k], v3[2][k]), out);
    }
}

}  // namespace sdfdem
