// Placing new particles: random non-overlapping spheres in a box (random sequential addition),
// a simple cubic lattice, or an explicit list; diameters fixed or drawn from a truncated
// uniform, normal or log-normal distribution; optionally only in the free space of the walls.
//
// Random numbers come from std::mt19937_64 (its sequence is fixed by the C++ standard) turned
// into doubles by our own code, so an insertion is the same on every platform and thread count.
// An insertion that cannot be done (the region is too full) throws UsageError with the number
// that could be placed, so the user knows what to ask for instead.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "solver/engine/vec3.h"
#include "solver/scenario/scenario.h"

namespace sdfdem {

struct NewParticle {
    Vec3 position;
    double radius;
};

class PortableRandom;

/// One diameter drawn from the distribution (truncated ones by rejection). Throws UsageError
/// when a truncated distribution almost never falls inside its [min, max].
double drawDiameter(const DiameterSpec& d, PortableRandom& rng);

/// The smallest diameter a distribution can produce (for the time-step check).
double smallestDiameter(const DiameterSpec& d);
/// The largest diameter a distribution can produce (for the neighbour skin and wall bands).
double largestDiameter(const DiameterSpec& d);

/// The densest random sequential packing of spheres fills about 0.38 of a box (0.38 for equal
/// spheres: Cooper 1988, Phys. Rev. A 38, 522; Torquato, Uche & Stillinger 2006, Phys. Rev.
/// E 74, 061308); no random
/// insertion can place more.
constexpr double kRandomPackingLimit = 0.38;

/// Throws UsageError, before anything is drawn or allocated, when a random insertion by count
/// or mass asks for more sphere volume than random placement can fit in its region: even at
/// its smallest diameter the request fills more than kRandomPackingLimit of it.
/// @param spec     the insertion (other patterns pass)
/// @param density  of its material (for insertion by mass)
void checkRandomInsertionFits(const InsertionSpec& spec, double density);

/// Everything an insertion must not overlap: existing particles and the walls.
struct InsertionObstacles {
    const std::vector<Vec3>* positions = nullptr;  ///< existing particles
    const std::vector<double>* radii = nullptr;
    /// Smallest φ of all walls at a world point (+∞ without walls).
    std::function<double(const Vec3&)> wallDistance;
};

/// @param spec      the insertion
/// @param seed      the scenario's seed; each insertion index gets its own stream
/// @param density   of the insertion's material (for insertion by mass)
/// @param index     the insertion's position in the scenario (0-based)
std::vector<NewParticle> placeInsertion(const InsertionSpec& spec, std::uint64_t seed,
                                        std::size_t index, double density,
                                        const InsertionObstacles& obstacles);

}  // namespace sdfdem
