// The memory a run will need, estimated from its scenario before any particle is placed, so
// that a run too large for the machine is refused with the estimate (--max-memory) instead of
// allocating for minutes and being killed.
//
// Example:
//   const RunMemory need = estimateRunMemory(scenario);
//   if (need.onMachine(ranksOnNode) > limit) ...  // "about 1.2e7 particles, 23.4 GiB"
#pragma once

#include "solver/scenario/scenario.h"

namespace sdfdem {

/// Bytes per particle of a running simulation, all it carries: its state and the copies the
/// step keeps (positions at the last rebuild, the order's scratch), its share of the
/// neighbour and wall contact lists with their spring histories, and the vector growth
/// headroom. Measured: the 51,200-sphere lattice peaks at 126 MiB, 86 MiB of it the particles
/// (1.7 KiB each); 2 KiB leaves room for denser contact networks.
constexpr double kBytesPerParticle = 2048.0;

/// The number of particles an insertion makes: its count or positions; a lattice's points; a
/// mass or volume fraction over the mean sphere's mass or volume (the mean diameter's sphere,
/// which under-counts a wide distribution by the factor E[d]³ / E[d³], at most a few).
/// @param density  of the insertion's material
double expectedParticleCount(const InsertionSpec& spec, double density);

struct RunMemory {
    double particles = 0.0;      ///< all insertions together
    double particleBytes = 0.0;  ///< what they take: each MPI rank holds all of them
    double gridBytes = 0.0;      ///< the wall grids: one copy per machine, its ranks share it
    double bytes() const { return particleBytes + gridBytes; }
    /// The machine's share when `ranks` ranks of an MPI run are on it.
    double onMachine(int ranks) const { return particleBytes * ranks + gridBytes; }
};

/// The particles of every insertion times kBytesPerParticle, plus each wall grid's size in
/// memory (what OpenVDB recorded when it wrote the grid; else its file's size).
RunMemory estimateRunMemory(const Scenario& scenario);

}  // namespace sdfdem
