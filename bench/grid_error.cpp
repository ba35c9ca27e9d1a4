// grid_error: the error of any level-set grid against the exact signed distance of its mesh,
// on a seeded random sample of active voxels. Used by bench/mesh2sdf_vs_openvdb to compare
// mesh2sdf's grids with OpenVDB's on equal terms.
//
//   grid_error GRID.vdb MESH --unit m [--sample 20000] [--seed 1]
// prints: active=<n> sampled=<n> max_vox=<e> rms_vox=<e> sign_errors=<n>
#include <iostream>
#include <random>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <CLI/CLI.hpp>

#include "core/error.h"
#include "mesh/mesh_diagnosis.h"
#include "mesh/mesh_distance.h"
#include "mesh/mesh_import.h"
#include "mesh/pseudonormal_sign.h"
#include "sdfgrid/grid_validation.h"

int main(int argc, char** argv) {
    std::string gridPath, meshPath, unit = "mm";
    std::size_t sample = 20000;
    unsigned seed = 1;
    CLI::App app{"grid_error: a grid's error against the exact distance to its mesh"};
    app.add_option("grid", gridPath)->required();
    app.add_option("mesh", meshPath)->required();
    app.add_option("--unit", unit);
    app.add_option("--sample", sample);
    app.add_option("--seed", seed);
    CLI11_PARSE(app, argc, argv);
    try {
        using namespace sdfdem;
        const WallGrid wall = loadWallGrid(gridPath, "");
        MeshImportOptions io;
        io.unit = unit;
        const ImportedMesh mesh = importMesh(meshPath, io);
        if (!diagnoseMesh(mesh.mesh).watertight())
            throw InputError("grid_error needs a watertight mesh for the exact sign");
        const MeshDistance distance(mesh.mesh);
        const PseudonormalSign sign(mesh.mesh);
        std::vector<openvdb::Coord> active;
        for (auto it = wall.grid->cbeginValueOn(); it; ++it) active.push_back(it.getCoord());
        std::mt19937_64 rng(seed);
        std::shuffle(active.begin(), active.end(), rng);
        if (active.size() > sample) active.resize(sample);
        std::vector<double> err(active.size());
        std::vector<int> signErr(active.size());
        auto acc = wall.grid->getConstAccessor();
        std::vector<float> value(active.size());
        for (std::size_t i = 0; i < active.size(); ++i) value[i] = acc.getValue(active[i]);
        const double h = wall.voxelM;
        tbb::parallel_for(std::size_t(0), active.size(), [&](std::size_t i) {
            const openvdb::Vec3d w = wall.grid->indexToWorld(active[i]);
            const Eigen::Vector3d p(w.x(), w.y(), w.z());
            const MeshNearest n = distance.nearest(p);
            const double exact = sign.sign(p, n) * n.distance;
            err[i] = std::abs(value[i] - exact) / h;
            signErr[i] = std::abs(exact) > 1e-3 * h && (value[i] < 0) != (exact < 0);
        });
        double maxErr = 0, sum2 = 0;
        long signs = 0;
        for (std::size_t i = 0; i < err.size(); ++i) {
            maxErr = std::max(maxErr, err[i]);
            sum2 += err[i] * err[i];
            signs += signErr[i];
        }
        std::cout << fmt::format(
            "active={} sampled={} max_vox={:.3e} rms_vox={:.3e} sign_errors={}\n",
            wall.grid->activeVoxelCount(), err.size(), maxErr,
            std::sqrt(sum2 / std::max<std::size_t>(1, err.size())), signs);
    } catch (const sdfdem::InputError& e) {
        std::cerr << "grid_error: " << e.what() << "\n";
        return e.exitCode();
    }
    return 0;
}
