#include "solver/diefill/die_fill_fields.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace sdfdem {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Field2 makeField(double u0, double u1, double v0, double v1, double bin) {
    Field2 f;
    f.nu = std::max(1, static_cast<int>(std::ceil((u1 - u0) / bin - 1e-9)));
    f.nv = std::max(1, static_cast<int>(std::ceil((v1 - v0) / bin - 1e-9)));
    f.u0 = u0;
    f.v0 = v0;
    f.du = (u1 - u0) / f.nu;
    f.dv = (v1 - v0) / f.nv;
    f.value.assign(static_cast<std::size_t>(f.nu) * f.nv, 0.0);
    return f;
}

Vec3 toVec(const Vec3Spec& v) {
    return Vec3(v[0], v[1], v[2]);
}

}  // namespace

double meanDiameter(const Particles& p) {
    double d = 0.0;
    for (double r : p.radius) d += 2.0 * r;
    return p.size() ? d / static_cast<double>(p.size()) : 0.0;
}

VelocityField frontVelocityField(const DieFill& fill, const Simulation& sim, double bin) {
    const DieFillSpec& spec = fill.spec();
    const Particles& p = sim.particles();
    const WallKinematics shoe = sim.wallKinematics(fill.shoeWall());
    const double d = meanDiameter(p);
    VelocityField field;
    field.time = sim.time();
    const double zTop = fill.tableTop() + (spec.shoeInnerMax[2] - spec.shoeInnerMin[2]);
    field.u = makeField(spec.shoeInnerMin[0], spec.shoeInnerMax[0], fill.tableTop(), zTop, bin);
    field.w = field.u;
    field.count = field.u;
    const double yFront = spec.shoeInnerMin[1];
    for (std::size_t k = 0; k < p.size(); ++k) {
        const Vec3 q = shoe.pose.toWall(p.position[k]);
        if (q.y() < yFront || q.y() > yFront + 2.0 * d) continue;
        const int col = static_cast<int>(std::floor((q.x() - field.u.u0) / field.u.du));
        const int row = static_cast<int>(std::floor((p.position[k].z() - field.u.v0) / field.u.dv));
        if (col < 0 || col >= field.u.nu || row < 0 || row >= field.u.nv) continue;
        const std::size_t b = static_cast<std::size_t>(row) * field.u.nu + col;
        const Vec3 v = p.velocity[k] - shoe.velocityAt(p.position[k]);
        field.u.value[b] += v.x();
        field.w.value[b] += v.z();
        field.count.value[b] += 1.0;
    }
    for (std::size_t b = 0; b < field.count.value.size(); ++b) {
        const double n = field.count.value[b];
        field.u.value[b] = n > 0 ? field.u.value[b] / n : kNaN;
        field.w.value[b] = n > 0 ? field.w.value[b] / n : kNaN;
    }
    return field;
}

/// The downward force per area on the die's floor-like faces, in bins of `bin` over the
/// cavity's box. Zero where no contact presses: the map shows where the powder loads the floor.
Field2 floorLoadMap(const DieFill& fill, const Simulation& sim, double bin) {
    const DieFillSpec& spec = fill.spec();
    const double d = meanDiameter(sim.particles());
    Field2 f =
        makeField(spec.cavityMin[0], spec.cavityMax[0], spec.cavityMin[1], spec.cavityMax[1], bin);
    const double cos25 = std::cos(25.0 * M_PI / 180.0);
    for (const Simulation::WallContactLoad& c : sim.wallContactLoads(fill.dieWall())) {
        if (c.normal.z() < cos25 || c.point.z() > fill.tableTop() - d) continue;
        const int col = static_cast<int>(std::floor((c.point.x() - f.u0) / f.du));
        const int row = static_cast<int>(std::floor((c.point.y() - f.v0) / f.dv));
        if (col < 0 || col >= f.nu || row < 0 || row >= f.nv) continue;
        f.value[static_cast<std::size_t>(row) * f.nu + col] -= c.force.z() / (f.du * f.dv);
    }
    return f;
}

FillMaps computeFillMaps(const DieFill& fill, const Simulation& sim, double bin) {
    const DieFillSpec& spec = fill.spec();
    const Particles& p = sim.particles();
    const double d = meanDiameter(p);
    const Vec3 lo = toVec(spec.cavityMin);
    const Vec3 hi(spec.cavityMax[0], spec.cavityMax[1], fill.tableTop());
    const Wall& die = sim.walls()[fill.dieWall()];
    const RigidPose diePose = sim.wallKinematics(fill.dieWall()).pose;
    FillMaps maps;
    maps.top = makeField(lo.x(), hi.x(), lo.y(), hi.y(), bin);
    maps.cut = makeField(lo.x(), hi.x(), lo.z(), hi.z(), bin);
    const double slab = std::max(d, 1e-4);

    // Free volume of every bin, from the die's grid.
    auto freeVolume = [&](Field2& f, bool top) {
        std::vector<double> free(f.value.size());
        tbb::parallel_for(tbb::blocked_range<int>(0, f.nv), [&](const auto& r) {
            for (int row = r.begin(); row != r.end(); ++row)
                for (int col = 0; col < f.nu; ++col) {
                    const double u = f.u0 + col * f.du, v = f.v0 + row * f.dv;
                    const Vec3 a = top ? Vec3(u, v, lo.z()) : Vec3(u, -slab, v);
                    const Vec3 b =
                        top ? Vec3(u + f.du, v + f.dv, hi.z()) : Vec3(u + f.du, slab, v + f.dv);
                    free[static_cast<std::size_t>(row) * f.nu + col] =
                        integrateFreeVolume(die.shape, diePose, a, b, fill.tableTop());
                }
        });
        return free;
    };
    // Solid volume of every bin: each sphere counted with the part of it inside the bin.
    auto solidVolume = [&](Field2& f, bool top) {
        std::vector<double> solid(f.value.size(), 0.0);
        for (std::size_t k = 0; k < p.size(); ++k) {
            const Vec3& x = p.position[k];
            if (!fill.inDie(x)) continue;
            const double r = p.radius[k];
            const double vSphere = 4.0 / 3.0 * M_PI * r * r * r;
            const double u = x.x(), v = top ? x.y() : x.z();
            const int c0 = std::max(0, static_cast<int>(std::floor((u - r - f.u0) / f.du)));
            const int c1 = std::min(f.nu - 1, static_cast<int>(std::floor((u + r - f.u0) / f.du)));
            const int r0 = std::max(0, static_cast<int>(std::floor((v - r - f.v0) / f.dv)));
            const int r1 = std::min(f.nv - 1, static_cast<int>(std::floor((v + r - f.v0) / f.dv)));
            for (int row = r0; row <= r1; ++row)
                for (int col = c0; col <= c1; ++col) {
                    const double bu = f.u0 + col * f.du, bv = f.v0 + row * f.dv;
                    const Vec3 a = top ? Vec3(bu, bv, lo.z() - r) : Vec3(bu, -slab, bv);
                    const Vec3 b = top ? Vec3(bu + f.du, bv + f.dv, hi.z() + r)
                                       : Vec3(bu + f.du, slab, bv + f.dv);
                    solid[static_cast<std::size_t>(row) * f.nu + col] +=
                        vSphere * sphereFractionInBox(x, r, a, b);
                }
        }
        return solid;
    };
    for (const bool top : {true, false}) {
        Field2& f = top ? maps.top : maps.cut;
        const std::vector<double> free = freeVolume(f, top);
        const std::vector<double> solid = solidVolume(f, top);
        const double binVolume = f.du * f.dv * (top ? hi.z() - lo.z() : 2.0 * slab);
        for (std::size_t b = 0; b < f.value.size(); ++b)
            // Bins that are mostly wall material say nothing about the powder.
            f.value[b] = free[b] > 0.25 * binVolume ? solid[b] / free[b] : kNaN;
    }
    maps.floorLoad = floorLoadMap(fill, sim, 2.0 * bin);
    return maps;
}

}  // namespace sdfdem
