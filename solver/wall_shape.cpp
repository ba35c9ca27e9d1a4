#include "solver/wall_shape.h"

#include <atomic>
#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>
#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/GridHandle.h>
#include <nanovdb/util/OpenToNanoVDB.h>
#include <openvdb/openvdb.h>

#include "core/error.h"
#include "sdfgrid/grid_validation.h"

namespace sdfdem {

struct WallShape::Grid {
    nanovdb::GridHandle<nanovdb::HostBuffer> handle;
    const nanovdb::NanoGrid<float>* grid = nullptr;
    /// Unique for the process's lifetime, unlike the address (a freed grid's memory can hold
    /// the next one), so per-thread accessor caches can tell grids apart.
    std::uint64_t serial = 0;
};

namespace {
std::atomic<std::uint64_t> gNextGridSerial{1};
}

WallShape WallShape::plane(const Vec3& point, const Vec3& normal) {
    WallShape s;
    s.isPlane_ = true;
    s.planePoint_ = point;
    s.planeNormal_ = normal.normalized();
    const double inf = std::numeric_limits<double>::infinity();
    s.boundsMin_ = Vec3::Constant(-inf);
    s.boundsMax_ = Vec3::Constant(inf);
    return s;
}

WallShape WallShape::fromGrid(const WallGrid& wall) {
    const openvdb::FloatGrid& g = *wall.grid;
    const openvdb::math::Transform& xf = g.transform();
    const openvdb::Vec3d o = xf.indexToWorld(openvdb::Vec3d(0, 0, 0));
    const double h = wall.voxelM;
    // The sampler maps wall-frame points to index space by (x − origin)/h, so the grid must
    // have an axis-aligned uniform transform; sdfgrid has checked the voxels are uniform.
    for (int axis = 0; axis < 3; ++axis) {
        openvdb::Vec3d e(0, 0, 0);
        e[axis] = 1.0;
        const openvdb::Vec3d d = xf.indexToWorld(e) - o;
        for (int c = 0; c < 3; ++c) {
            const double want = c == axis ? h : 0.0;
            if (!xf.isLinear() || std::abs(d[c] - want) > 1e-9 * h)
                throw UsageError(
                    fmt::format("{} grid '{}': its index space is rotated or sheared relative to "
                                "its world frame; sdfdem needs an axis-aligned voxel grid",
                                wall.file, wall.name),
                    "regenerate it with mesh2sdf, and rotate the wall with the scenario's "
                    "rotation key instead");
        }
    }
    auto data = std::make_shared<Grid>();
    data->handle = nanovdb::openToNanoVDB(g);
    data->grid = data->handle.grid<float>();
    data->serial = gNextGridSerial++;
    SDFDEM_ASSERT(data->grid != nullptr, "openToNanoVDB of a FloatGrid gives a float grid");

    WallShape s;
    s.isPlane_ = false;
    s.voxel_ = h;
    s.invVoxel_ = 1.0 / h;
    s.exteriorBand_ = wall.exteriorBandM;
    s.origin_ = Vec3(o[0], o[1], o[2]);
    const openvdb::CoordBBox box = g.evalActiveVoxelBoundingBox();
    // One voxel of margin: trilinear stencils at the box's edge still see active values.
    s.boundsMin_ = s.origin_ + h * Vec3(box.min().x() - 1, box.min().y() - 1, box.min().z() - 1);
    s.boundsMax_ = s.origin_ + h * Vec3(box.max().x() + 1, box.max().y() + 1, box.max().z() + 1);
    s.grid_ = std::move(data);
    return s;
}

bool WallShape::farOutside(const Vec3& p, double margin) const {
    if (isPlane_) return false;
    return (p.array() < boundsMin_.array() - margin).any() ||
           (p.array() > boundsMax_.array() + margin).any();
}

bool WallShape::sample(const Vec3& p, WallSample& out) const {
    if (isPlane_) {
        // φ = (x − p0) · n̂: exact, and its gradient is n̂ everywhere.
        out.phi = (p - planePoint_).dot(planeNormal_);
        out.gradient = planeNormal_;
        return true;
    }
    if (farOutside(p, 0.0)) return false;
    const Vec3 u = (p - origin_) * invVoxel_;
    const double fx = std::floor(u.x()), fy = std::floor(u.y()), fz = std::floor(u.z());
    const double x = u.x() - fx, y = u.y() - fy, z = u.z() - fz;
    nanovdb::Coord ijk(static_cast<int>(fx), static_cast<int>(fy), static_cast<int>(fz));
    // One accessor per thread and grid, kept between calls: its cached path to the last leaf
    // makes the next particle's lookup (usually in the same leaf, particles being in Morton
    // order) nearly free. It is a pure cache; the values read do not depend on it.
    using Accessor = nanovdb::DefaultReadAccessor<float>;
    thread_local std::uint64_t cachedSerial = 0;
    thread_local std::optional<Accessor> cachedAccessor;
    if (cachedSerial != grid_->serial) {
        cachedAccessor.emplace(grid_->grid->getAccessor());
        cachedSerial = grid_->serial;
    }
    Accessor& acc = *cachedAccessor;
    double v[2][2][2];
    // Most stencils lie inside one 8³ leaf: read them from it directly, without eight trips
    // through the tree.
    const auto* leaf = acc.probeLeaf(ijk);
    if (leaf && (ijk[0] & 7) < 7 && (ijk[1] & 7) < 7 && (ijk[2] & 7) < 7) {
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b)
                for (int c = 0; c < 2; ++c) v[a][b][c] = leaf->getValue(ijk.offsetBy(a, b, c));
    } else {
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b)
                for (int c = 0; c < 2; ++c) v[a][b][c] = acc.getValue(ijk.offsetBy(a, b, c));
    }
    interpolate(v, x, y, z, out);
    return true;
}

void WallShape::interpolate(const double (&v)[2][2][2], double x, double y, double z,
                            WallSample& out) const {
    // Trilinear interpolation φ(x,y,z) = Σ v_abc · wa(x) wb(y) wc(z), and its exact partials.
    const double x0 = 1.0 - x, y0 = 1.0 - y, z0 = 1.0 - z;
    const double c00 = v[0][0][0] * z0 + v[0][0][1] * z, c01 = v[0][1][0] * z0 + v[0][1][1] * z;
    const double c10 = v[1][0][0] * z0 + v[1][0][1] * z, c11 = v[1][1][0] * z0 + v[1][1][1] * z;
    const double c0 = c00 * y0 + c01 * y, c1 = c10 * y0 + c11 * y;
    out.phi = c0 * x0 + c1 * x;
    const double dx = c1 - c0;
    const double dy = (c01 - c00) * x0 + (c11 - c10) * x;
    const double d00 = v[0][0][1] - v[0][0][0], d01 = v[0][1][1] - v[0][1][0];
    const double d10 = v[1][0][1] - v[1][0][0], d11 = v[1][1][1] - v[1][1][0];
    const double dz = (d00 * y0 + d01 * y) * x0 + (d10 * y0 + d11 * y) * x;
    out.gradient = Vec3(dx, dy, dz) * invVoxel_;
}

void WallShape::fillStencil(const Vec3& p, WallStencil& st) const {
    st.valid = false;
    if (isPlane_ || farOutside(p, 0.0)) return;
    const Vec3 u = (p - origin_) * invVoxel_;
    const nanovdb::Coord base(static_cast<int>(std::floor(u.x())) - 1,
                              static_cast<int>(std::floor(u.y())) - 1,
                              static_cast<int>(std::floor(u.z())) - 1);
    auto acc = grid_->grid->getAccessor();
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
            for (int c = 0; c < 4; ++c) st.v[a][b][c] = acc.getValue(base.offsetBy(a, b, c));
    st.base[0] = base[0];
    st.base[1] = base[1];
    st.base[2] = base[2];
    st.valid = true;
}

bool WallShape::sample(const Vec3& p, const WallStencil& st, WallSample& out) const {
    if (!st.valid) return sample(p, out);
    const Vec3 u = (p - origin_) * invVoxel_;
    const double fx = std::floor(u.x()), fy = std::floor(u.y()), fz = std::floor(u.z());
    const int a0 = static_cast<int>(fx) - st.base[0], b0 = static_cast<int>(fy) - st.base[1],
              c0 = static_cast<int>(fz) - st.base[2];
    // The stencil holds cells base .. base + 2; outside (the point moved a voxel) or outside the
    // grid's box, where sample() answers false, the grid decides.
    if (a0 < 0 || a0 > 2 || b0 < 0 || b0 > 2 || c0 < 0 || c0 > 2 || farOutside(p, 0.0))
        return sample(p, out);
    double v[2][2][2];
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
            for (int c = 0; c < 2; ++c) v[a][b][c] = st.v[a0 + a][b0 + b][c0 + c];
    interpolate(v, u.x() - fx, u.y() - fy, u.z() - fz, out);
    return true;
}

}  // namespace sdfdem
