// The shipped die-fill CAD (geometries/): every STL read through mesh2sdf's import is closed,
// outward oriented, without degenerate faces, of the analytic volume and the specified box;
// each converts with mesh2sdf at 0.1 mm and passes sdfcheck for 1 mm particles; the bushing's
// 3 mm annulus is a narrow gap for 4 mm particles and not for 1 mm ones.
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "mesh/mesh_diagnosis.h"
#include "mesh/mesh_import.h"
#include "test_meshes.h"
#include "tool_run.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

const fs::path kGeometries = fs::path(SDFDEM_SOURCE_DIR) / "geometries";
constexpr double kPlate = 140.0 * 60.0 * 20.0;  // mm³

// Area of the gear's profile polygon (shoelace), from the points the CAD source echoes.
double gearProfileArea() {
    std::ifstream in(kGeometries / "die_gear_profile.csv");
    std::vector<std::pair<double, double>> p;
    std::string line;
    while (std::getline(in, line)) {
        const auto comma = line.find(',');
        p.emplace_back(std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1)));
    }
    EXPECT_GE(p.size(), 12u * 2u * 9u) << "12 teeth, two flanks of at least 8 segments";
    double twice = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto& a = p[i];
        const auto& b = p[(i + 1) % p.size()];
        twice += a.first * b.second - b.first * a.second;
    }
    return 0.5 * std::abs(twice);
}

struct Part {
    std::string file;
    double volume;    // analytic, mm³ (the solid)
    double cavity;    // analytic free volume to fill, mm³ (0 when not a die)
    Vector3d lo, hi;  // bounding box, mm
};

std::vector<Part> parts() {
    const double pi = M_PI;
    const Vector3d tableLo(-70, -30, -20), tableHi(70, 30, 0);
    const double cylinder = pi * 8 * 8 * 12;
    const double box = 24.0 * 12 * 12;
    const double gear = gearProfileArea() * 12;
    const double bushing = pi * (13 * 13 - 5 * 5) * 4 + pi * (8 * 8 - 5 * 5) * 10;
    std::vector<Part> list = {{"die_cylinder.stl", kPlate - cylinder, cylinder, tableLo, tableHi},
                              {"die_box.stl", kPlate - box, box, tableLo, tableHi},
                              {"die_gear.stl", kPlate - gear, gear, tableLo, tableHi},
                              {"die_bushing.stl", kPlate - bushing, bushing, tableLo, tableHi},
                              {"shoe.stl", (46.0 * 46 - 40.0 * 40) * 30, 0, Vector3d(-23, -23, 0.2),
                               Vector3d(23, 23, 30.2)},
                              {"validation/flat_plate.stl", 100.0 * 100 * 5, 0,
                               Vector3d(-50, -50, -5), Vector3d(50, 50, 0)}};
    // The plate tilted by 20° about y: x' = x cos θ + z sin θ, z' = −x sin θ + z cos θ.
    const double c = std::cos(20 * pi / 180), s = std::sin(20 * pi / 180);
    Vector3d lo = Vector3d::Constant(1e9), hi = -lo;
    for (double x : {-50.0, 50.0})
        for (double z : {-5.0, 0.0}) {
            const Vector3d p(x * c + z * s, 0, -x * s + z * c);
            lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
        }
    lo.y() = -50, hi.y() = 50;
    list.push_back({"validation/inclined_plane_20deg.stl", 100.0 * 100 * 5, 0, lo, hi});
    for (int d : {6, 8, 10, 12})
        list.push_back({fmt::format("validation/silo_D{}.stl", d),
                        pi * 33 * 33 * 83 - pi * 30 * 30 * 80 - pi * (d / 2.0) * (d / 2.0) * 3,
                        pi * 30 * 30 * 80, Vector3d(-33, -33, -3), Vector3d(33, 33, 80)});
    // The coarse-grain validation's walls (bench/coarse_grain).
    for (int d : {24, 30, 36})
        list.push_back({fmt::format("validation/silo72_D{}.stl", d),
                        pi * 39 * 39 * 53 - pi * 36 * 36 * 50 - pi * (d / 2.0) * (d / 2.0) * 3,
                        pi * 36 * 36 * 50, Vector3d(-39, -39, -3), Vector3d(39, 39, 50)});
    list.push_back(
        {"validation/die_cylinder_6mm.stl", kPlate - pi * 8 * 8 * 6, 0, tableLo, tableHi});
    list.push_back({"validation/shoe_24mm.stl", (30.0 * 30 - 24.0 * 24) * 15, 0,
                    Vector3d(-15, -15, 0.2), Vector3d(15, 15, 15.2)});
    list.push_back({"validation/pedestal.stl", pi * 60 * 60 * 10, 0, Vector3d(-60, -60, -10),
                    Vector3d(60, 60, 0)});
    // The suction-fill die: a through-hole, and the punch that stands in it.
    list.push_back({"die_through.stl", kPlate - pi * 8 * 8 * 20, 0, tableLo, tableHi});
    list.push_back(
        {"punch.stl", pi * 7.9 * 7.9 * 20, 0, Vector3d(-7.9, -7.9, -20), Vector3d(7.9, 7.9, 0)});
    return list;
}

TEST(Geometries, EveryShippedStlIsClosedOutwardAndOfItsAnalyticVolume) {
    std::cout << "| file | triangles | bounding box (mm) | volume, mesh (mm³) | analytic | free "
                 "volume, mesh | analytic |\n";
    for (const Part& part : parts()) {
        SCOPED_TRACE(part.file);
        MeshImportOptions o;
        o.unit = "mm";
        const ImportedMesh in = importMesh(kGeometries / part.file, o);
        const MeshDiagnosis d = diagnoseMesh(in.mesh);
        EXPECT_EQ(d.boundaryEdges, 0u);
        EXPECT_EQ(d.nonManifoldEdges, 0u) << "every edge shared by exactly two faces";
        EXPECT_EQ(d.inconsistentEdges, 0u);
        EXPECT_EQ(d.degenerateFaces, 0u);
        EXPECT_GT(d.signedVolume, 0.0) << "outward oriented";
        const double volume = d.signedVolume * 1e9;  // mm³
        EXPECT_NEAR(volume, part.volume, 0.005 * part.volume);
        // The cavity: what the die plate lost (dies), or the silo's inner volume.
        double cavity = 0;
        if (part.file.rfind("die_", 0) == 0) cavity = kPlate - volume;
        if (part.file.find("silo") != std::string::npos) cavity = part.cavity;
        if (part.cavity > 0 && part.file.rfind("die_", 0) == 0) {
            EXPECT_NEAR(cavity, part.cavity, 0.005 * part.cavity) << "cavity volume";
        }
        for (int a = 0; a < 3; ++a) {
            EXPECT_NEAR(d.bbox.min[a] * 1e3, part.lo[a], 1e-4);
            EXPECT_NEAR(d.bbox.max[a] * 1e3, part.hi[a], 1e-4);
        }
        std::cout << fmt::format(
            "| {} | {} | [{:.4g}, {:.4g}] × [{:.4g}, {:.4g}] × [{:.4g}, {:.4g}] | {:.1f} | {:.1f} "
            "| {} | {} |\n",
            part.file, d.triangles, d.bbox.min.x() * 1e3, d.bbox.max.x() * 1e3,
            d.bbox.min.y() * 1e3, d.bbox.max.y() * 1e3, d.bbox.min.z() * 1e3, d.bbox.max.z() * 1e3,
            volume, part.volume,
            part.cavity > 0 && part.file.rfind("die_", 0) == 0 ? fmt::format("{:.1f}", cavity)
                                                               : "–",
            part.cavity > 0 ? fmt::format("{:.1f}", part.cavity) : "–");
    }
}

using test::ToolRun;

ToolRun run(const std::string& tool, const std::string& args, const fs::path& dir) {
    ToolRun r = test::runTool(tool, args, dir);
    r.out += r.err;  // one transcript for the failure messages
    return r;
}

nlohmann::json readJson(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

TEST(Geometries, EachDieAndTheShoeConvertAndPassSdfcheckForOneMillimetreParticles) {
    const auto dir = test::freshDirectory("geometries_check");
    for (const char* part : {"die_cylinder", "die_box", "die_gear", "die_bushing", "shoe"}) {
        SCOPED_TRACE(part);
        const fs::path stl = kGeometries / (std::string(part) + ".stl");
        const fs::path vdb = dir / (std::string(part) + ".vdb");
        ToolRun r =
            run("mesh2sdf",
                stl.string() + " -o " + vdb.string() + " --voxel 0.1mm --band 1mm --quiet", dir);
        ASSERT_EQ(r.code, 0) << r.out;
        r = run("sdfcheck",
                vdb.string() + " --mesh " + stl.string() + " --particle-diameter 1mm --report " +
                    (dir / (std::string(part) + ".json")).string(),
                dir);
        EXPECT_EQ(r.code, 0) << r.out;
        if (std::string(part) != "die_bushing") continue;
        // The bushing: its 3 mm annulus (r from 5 to 8 mm, z from −14 to −4 mm) is no narrow
        // gap for 1 mm particles, and is one for 4 mm particles.
        const auto rep1 = readJson(dir / "die_bushing.json");
        EXPECT_EQ(rep1["counts"]["narrow_gap_voxels"], 0);
        r = run("sdfcheck",
                vdb.string() + " --particle-diameter 4mm --report " +
                    (dir / "die_bushing_4mm.json").string(),
                dir);
        EXPECT_EQ(r.code, 1) << "the 1 mm band is too narrow for 4 mm particles\n" << r.out;
        const auto rep4 = readJson(dir / "die_bushing_4mm.json");
        bool bandFails = false;
        for (const auto& c : rep4["checks"])
            if (c["name"] == "exterior band ≥ radius + margin") bandFails = c["verdict"] == "FAIL";
        EXPECT_TRUE(bandFails);
        ASSERT_GT(rep4["counts"]["narrow_gap_voxels"].get<int>(), 1000) << r.out;
        nlohmann::json ring;
        for (const auto& t : rep4["thin_features"])
            if (t["kind"] == "narrow gap" && ring.is_null()) ring = t;  // largest first
        ASSERT_FALSE(ring.is_null());
        EXPECT_NEAR(ring["min_width_m"].get<double>(), 3e-3, 0.15e-3);
        EXPECT_NEAR(ring["bbox_m"]["max"][0].get<double>(), 6.5e-3, 0.3e-3)
            << "mid-radius of the annulus";
        EXPECT_NEAR(ring["bbox_m"]["min"][0].get<double>(), -6.5e-3, 0.3e-3);
        EXPECT_GE(ring["bbox_m"]["min"][2].get<double>(), -14.05e-3);
        EXPECT_LE(ring["bbox_m"]["max"][2].get<double>(), -3.95e-3);
        EXPECT_NEAR(ring["centroid_m"][0].get<double>(), 0.0, 0.2e-3) << "a ring about the axis";
    }
}

}  // namespace
}  // namespace sdfdem
