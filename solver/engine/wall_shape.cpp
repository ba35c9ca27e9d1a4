#include "solver/engine/wall_shape.h"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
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
    MachineCopy bytes;  ///< the NanoVDB grid, in this process or shared by the machine's ranks
    const nanovdb::NanoGrid<float>* grid = nullptr;
    /// Unique for the process's lifetime, unlike the address (a freed grid's memory can hold
    /// the next one), so per-thread accessor caches can tell grids apart.
    std::uint64_t serial = 0;
};

namespace {

std::atomic<std::uint64_t> gNextGridSerial{1};

/// What a WallShape needs besides the NanoVDB grid: plain values, copied byte for byte to the
/// other ranks of a machine (MachineCopy::facts).
struct GridFacts {
    double voxel = 0.0, exteriorBand = 0.0;
    double origin[3] = {}, boundsMin[3] = {}, boundsMax[3] = {};
    bool hasOpening = false;
    double openingSearch = 0.0, openingWidth = 0.0, openingAt[3] = {};
};

/// Throws unless the grid's index space is its world frame, scaled and shifted: the sampler
/// maps wall-frame points to index space by (x − origin)/h.
void requireAxisAlignedVoxels(const WallGrid& wall) {
    const openvdb::math::Transform& xf = wall.grid->transform();
    const openvdb::Vec3d o = xf.indexToWorld(openvdb::Vec3d(0, 0, 0));
    const double h = wall.voxelM;
    // sdfgrid has checked the voxels are uniform.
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
}

}  // namespace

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

MachineCopy packWallGrid(const WallGrid& wall) {
    requireAxisAlignedVoxels(wall);
    const openvdb::FloatGrid& g = *wall.grid;
    const openvdb::Vec3d o = g.transform().indexToWorld(openvdb::Vec3d(0, 0, 0));
    const double h = wall.voxelM;
    GridFacts f;
    f.voxel = h;
    f.exteriorBand = wall.exteriorBandM;
    const openvdb::CoordBBox box = g.evalActiveVoxelBoundingBox();
    for (int c = 0; c < 3; ++c) {
        f.origin[c] = o[c];
        // One voxel of margin: trilinear stencils at the box's edge still see active values.
        f.boundsMin[c] = o[c] + h * (box.min()[c] - 1);
        f.boundsMax[c] = o[c] + h * (box.max()[c] + 1);
    }
    if (wall.opening) {
        f.hasOpening = true;
        f.openingSearch = wall.opening->searchM;
        f.openingWidth = wall.opening->narrowestM;
        for (int c = 0; c < 3; ++c) f.openingAt[c] = wall.opening->atM[c];
    }
    auto handle =
        std::make_shared<nanovdb::GridHandle<nanovdb::HostBuffer>>(nanovdb::openToNanoVDB(g));
    MachineCopy copy;
    copy.facts.resize(sizeof f);
    std::memcpy(copy.facts.data(), &f, sizeof f);
    copy.data = handle->data();
    copy.size = handle->size();
    copy.keep = std::move(handle);
    return copy;
}

WallShape WallShape::fromGrid(const WallGrid& grid) {
    return fromPackedGrid(packWallGrid(grid));
}

WallShape WallShape::fromPackedGrid(MachineCopy bytes) {
    GridFacts f;
    SDFDEM_ASSERT(bytes.facts.size() == sizeof f, "the facts packWallGrid wrote");
    std::memcpy(&f, bytes.facts.data(), sizeof f);
    auto data = std::make_shared<Grid>();
    // NanoVDB grids are read in place: the buffer must keep NanoVDB's alignment.
    SDFDEM_ASSERT(reinterpret_cast<std::uintptr_t>(bytes.data) % NANOVDB_DATA_ALIGNMENT == 0,
                  "a NanoVDB buffer is aligned");
    data->grid = reinterpret_cast<const nanovdb::NanoGrid<float>*>(bytes.data);
    SDFDEM_ASSERT(bytes.size >= sizeof(nanovdb::GridData) &&
                      data->grid->gridType() == nanovdb::GridType::Float,
                  "openToNanoVDB of a FloatGrid gives a float grid");
    data->bytes = std::move(bytes);
    data->serial = gNextGridSerial++;

    WallShape s;
    s.isPlane_ = false;
    s.voxel_ = f.voxel;
    s.invVoxel_ = 1.0 / f.voxel;
    s.exteriorBand_ = f.exteriorBand;
    if (f.hasOpening)
        s.opening_ = WallOpening{f.openingSearch, f.openingWidth,
                                 Vec3(f.openingAt[0], f.openingAt[1], f.openingAt[2])};
    s.origin_ = Vec3(f.origin[0], f.origin[1], f.origin[2]);
    s.boundsMin_ = Vec3(f.boundsMin[0], f.boundsMin[1], f.boundsMin[2]);
    s.boundsMax_ = Vec3(f.boundsMax[0], f.boundsMax[1], f.boundsMax[2]);
    s.grid_ = std::move(data);
    return s;
}

bool WallShape::farOutside(const Vec3& p, double margin) const {
    if (isPlane_) return false;
    return (p.array() < boundsMin_.array() - margin).any() ||
           (p.array() > boundsMax_.array() + margin).any();
}

bool WallShape::sample(const Vec3& p, WallSample& out) const {
    WallCell cell;
    return sample(p, cell, out);
}

bool WallShape::sample(const Vec3& p, WallCell& cell, WallSample& out) const {
    if (isPlane_) {
        // φ = (x − p0) · n̂: exact, and its gradient is n̂ everywhere.
        out.phi = (p - planePoint_).dot(planeNormal_);
        out.gradient = planeNormal_;
        return true;
    }
    if (farOutside(p, 0.0)) return false;
    const Vec3 u = (p - origin_) * invVoxel_;
    const double fx = std::floor(u.x()), fy = std::floor(u.y()), fz = std::floor(u.z());
    const std::int32_t ijk[3] = {static_cast<std::int32_t>(fx), static_cast<std::int32_t>(fy),
                                 static_cast<std::int32_t>(fz)};
    if (!cell.valid || ijk[0] != cell.ijk[0] || ijk[1] != cell.ijk[1] || ijk[2] != cell.ijk[2])
        loadCell(ijk, cell);
    interpolate(cell, u.x() - fx, u.y() - fy, u.z() - fz, out);
    return true;
}

namespace {

/// One accessor per thread and grid, kept between calls: its cached path to the last leaf makes
/// the next particle's lookup (usually in the same leaf, particles being in Morton order)
/// nearly free. It is a pure cache; the values read do not depend on it.
nanovdb::DefaultReadAccessor<float>& threadAccessor(const nanovdb::NanoGrid<float>& grid,
                                                    std::uint64_t serial) {
    thread_local std::uint64_t cachedSerial = 0;
    thread_local std::optional<nanovdb::DefaultReadAccessor<float>> cachedAccessor;
    if (cachedSerial != serial) {
        cachedAccessor.emplace(grid.getAccessor());
        cachedSerial = serial;
    }
    return *cachedAccessor;
}

}  // namespace

bool WallShape::surelyBeyond(const Vec3& p, double distance) const {
    if (isPlane_) return false;
    if (farOutside(p, 0.0)) return true;
    // sample() returns the trilinear interpolant of the cell's corners, a convex combination of
    // them, or the crease planes' minimum where that is larger: never less than the least
    // corner.
    const Vec3 u = (p - origin_) * invVoxel_;
    const std::int32_t i = static_cast<std::int32_t>(std::floor(u.x()));
    const std::int32_t j = static_cast<std::int32_t>(std::floor(u.y()));
    const std::int32_t k = static_cast<std::int32_t>(std::floor(u.z()));
    auto& acc = threadAccessor(*grid_->grid, grid_->serial);
    for (int c = 0; c < 8; ++c) {
        const nanovdb::Coord corner(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
        if (static_cast<double>(acc.getValue(corner)) < distance) return false;
    }
    return true;
}

void WallShape::loadCell(const std::int32_t (&ijk)[3], WallCell& cell) const {
    auto& acc = threadAccessor(*grid_->grid, grid_->serial);
    auto read = [&](int a, int b, int c) {  // block index → grid value, a ∈ 0..5 ↔ ijk − 2 + a
        return static_cast<double>(
            acc.getValue(nanovdb::Coord(ijk[0] - 2 + a, ijk[1] - 2 + b, ijk[2] - 2 + c)));
    };
    // First the corners and their axis neighbours. When every corner is linear along every
    // axis, no crease passes through the cell (one would put a kink within a voxel of some
    // corner on the edge it crosses) and φ is linear in it: trilinear is exact.
    CellBlock block;
    for (int a = 1; a <= 4; ++a)
        for (int b = 1; b <= 4; ++b)
            for (int c = 1; c <= 4; ++c) block[a][b][c] = read(a, b, c);
    bool linear = true;
    for (int a = 2; a <= 3; ++a)
        for (int b = 2; b <= 3; ++b)
            for (int c = 2; c <= 3; ++c) {
                cell.v[a - 2][b - 2][c - 2] = block[a][b][c];
                linear = linear && nodeIsLinear(block, a, b, c, voxel_);
            }
    cell.planes = CellPlanes{};
    if (!linear) {
        // The shell around: the neighbours of the 4³ nodes whose planes may explain the cell.
        for (int a = 0; a <= 5; ++a)
            for (int b = 0; b <= 5; ++b)
                for (int c = 0; c <= 5; ++c)
                    if (a == 0 || a == 5 || b == 0 || b == 5 || c == 0 || c == 5)
                        block[a][b][c] = read(a, b, c);
        cell.planes = findCreasePlanes(block, voxel_);
    }
    cell.ijk[0] = ijk[0];
    cell.ijk[1] = ijk[1];
    cell.ijk[2] = ijk[2];
    cell.valid = true;
}

void WallShape::interpolate(const WallCell& cell, double x, double y, double z,
                            WallSample& out) const {
    // Trilinear interpolation φ(x,y,z) = Σ v_abc · wa(x) wb(y) wc(z), and its exact partials.
    const auto& v = cell.v;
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
    if (cell.planes.count == 0) return;
    // At a crease the faces' planes give the true distance, min_k φ_k, which the trilinear
    // interpolant of a concave function never exceeds; taking the larger of the two keeps the
    // trilinear value wherever the planes would undercut it (never adding overlap), and the
    // gradient is that of whichever is taken.
    int k;
    const double m = cell.planes.minimum(x, y, z, k);
    if (m > out.phi) {
        out.phi = m;
        const double* p = cell.planes.plane[k];
        out.gradient = Vec3(p[0], p[1], p[2]) * invVoxel_;
    }
}

}  // namespace sdfdem
