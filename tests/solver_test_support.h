// Scenarios built in code for the solver tests, and the wall grids they use, made by running
// mesh2sdf on meshes with known geometry (the SDF walls are tested as users make them).
#pragma once

#include <filesystem>
#include <string>

#include "solver/scenario/scenario.h"

namespace sdfdem::test {

/// A scenario without walls or particles: one material "glass" (2500 kg/m³) and one "steel",
/// linear spring–dashpot with k_n = kn, restitution damping, the given step and end.
Scenario baseScenario(double dt, double endTime, double kn);

/// A plate [−50, 50]² mm × [−5, 0] mm, top face z = 0, as a grid (mesh2sdf, voxel 0.5 mm,
/// band 2 mm). Made once per test run; the path of the .vdb.
std::filesystem::path plateGrid();

/// A closed box cavity [0, L]³ mm (free space inside) in a 2 mm thick shell, as a grid
/// (voxel 0.25 mm unless given, band 1.5 mm). Made once per test run.
std::filesystem::path boxCavityGrid(double sideMm, double voxelMm = 0.25);

/// A wall from a grid file, of material steel.
WallSpec gridWall(const std::string& name, const std::filesystem::path& grid);
/// An analytic plane wall through `point` with `normal`, of material steel.
WallSpec planeWall(const std::string& name, const Vec3Spec& point, const Vec3Spec& normal);
/// An insertion of explicit spheres of diameter d (m), glass.
InsertionSpec listInsertion(const std::vector<Vec3Spec>& positions, double d,
                            const Vec3Spec& velocity = {0, 0, 0});

/// A small die table: plate [−30, 30] × [−15, 15] × [−6, 0] mm with a box cavity 8 × 6 × 4 mm
/// at the centre, and a shoe: an open box, interior [−6, 6]² mm, walls 1 mm, z from 0.2 to 8 mm.
/// Made once per test run (mesh2sdf, voxel 0.1 mm).
struct SmallDie {
    std::filesystem::path die, shoe;
};
const SmallDie& smallDie();

/// A whole die fill, small: ~400 spheres of 1 mm poured into the shoe left of the die,
/// settled, carried across at 0.2 m/s (a scenario file's text, for the run and sweep tests).
std::string smallFillScenario();

/// What one head-on impact did: the normal speed after over before, how long the contact
/// lasted, its largest overlap.
struct Impact {
    double restitution = 0, contactTime = 0, largestOverlap = 0;
};

/// Runs `s` (no walls or insertions of its own; gravity as it says) with one sphere of diameter
/// d thrown at the plane z = 0 at speed v, or two meeting head-on at relative speed v, from 2 %
/// of d apart, until they part.
Impact collide(Scenario s, double d, double v, bool onPlane);

}  // namespace sdfdem::test
