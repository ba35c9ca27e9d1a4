// The die-filling job (docs/diefill.md): the phases of a fill and what is measured on the way.
//
//   pour    the insertion drops the powder into the shoe resting on the table left of the die
//   settle  until the kinetic energy per particle falls below settled_kinetic_energy × m̄ g d̄
//           (a criterion, not a fixed time); then the shoe's bulk density is measured
//   stroke  the shoe moves at shoe_speed along +x for `stroke` metres, across the die
//   rest    the shoe has stopped; the run ends when the die's powder is at rest
//
// Measured at every interval: the mass in the die (centre inside the cavity box, below the
// table top, in free space), the fill ratio δ = die mass / (cavity volume × bulk density), and
// the mass balance inserted = in shoe + on table + in die + off the table + lost (anything
// elsewhere is a leak). The cavity volume is integrated from the die's grid.
//
// Example:
//   DieFill fill(scenario, sim);          // integrates the cavity volume
//   while (!fill.done()) { sim.step(); fill.afterStep(sim); }
#pragma once

#include <string>
#include <vector>

#include "solver/engine/simulation.h"

namespace sdfdem {

enum class DieFillPhase { Settle = 0, Stroke = 1, Rest = 2, Done = 3 };
const char* phaseName(DieFillPhase phase);

/// Where each particle is.
struct MassBalance {
    std::uint64_t inDie = 0, inShoe = 0, onTable = 0, lost = 0, inserted = 0;
    /// Below the table top beyond the table's edge: powder pushed or thrown off the table,
    /// falling (it is lost when it leaves the domain).
    std::uint64_t offTable = 0;
    /// Below the table top over the table, outside the cavity box: through a wall, or in a
    /// part of the cavity the box misses. Either way the counts cannot be trusted.
    std::uint64_t elsewhere = 0;
    double dieMass = 0.0, shoeMass = 0.0;  ///< kg
    /// inserted = shoe + table + die + off the table + lost, and nothing elsewhere.
    bool exact() const {
        return elsewhere == 0 && inserted == inDie + inShoe + onTable + offTable + lost;
    }
};

/// The state a restart needs (checkpoint.h stores it).
struct DieFillState {
    int phase = 0;
    double strokeStart = -1.0;  ///< s
    double bulkDensity = 0.0;   ///< kg/m³, of the settled powder in the shoe
    double settledTime = -1.0;  ///< s
    double restTime = -1.0;     ///< s
};

class DieFill {
  public:
    /// Finds the die and shoe walls and integrates the cavity volume from the die's grid.
    DieFill(const Scenario& scenario, Simulation& sim);

    /// Advances the phases after a step (may start the shoe's motion).
    void afterStep(Simulation& sim);
    bool done() const { return phase() == DieFillPhase::Done; }
    DieFillPhase phase() const { return static_cast<DieFillPhase>(state_.phase); }

    MassBalance massBalance(const Simulation& sim) const;
    /// δ = die mass / (cavity volume × bulk density); 0 before the bulk density is known.
    double fillRatio(const Simulation& sim) const;
    double cavityVolume() const { return cavityVolume_; }
    double tableTop() const { return spec_.cavityMax[2]; }
    const DieFillState& state() const { return state_; }
    void restore(const DieFillState& state, Simulation& sim);

    /// True when the particle's centre is in the die cavity (cavity box, below the table top).
    bool inDie(const Vec3& x) const;
    /// True when the centre is inside the shoe's interior box at its current pose.
    bool inShoe(const Vec3& x, const WallKinematics& shoe) const;
    /// True when the centre is beyond the table's edge in x or y (outside the die grid's
    /// solid, whose extent is its bounding box less the exterior band).
    bool offTable(const Vec3& x, const WallKinematics& die) const;

    /// Bulk density of the powder in the shoe: the particle mass inside a box in the shoe's
    /// interior, 2 d̄ away from its walls and floor and below the bed surface − 2 d̄ (each
    /// sphere counted with the part of its volume inside), over the box's volume.
    double measureBulkDensity(const Simulation& sim) const;

    std::size_t shoeWall() const { return shoe_; }
    std::size_t dieWall() const { return die_; }
    const DieFillSpec& spec() const { return spec_; }

    /// Columns this job adds to series.csv, and their values now.
    static const char* seriesHeader();
    std::string seriesValues(const Simulation& sim) const;

  private:
    void startStroke(Simulation& sim, double time);
    /// Kinetic energy per particle over m̄ g d̄, for the particles that `select` picks.
    template <typename Select>
    double reducedKineticEnergy(const Simulation& sim, Select select) const;

    DieFillSpec spec_;
    static constexpr std::size_t kNoPunch = ~std::size_t{0};
    std::size_t die_ = 0, shoe_ = 0, punch_ = kNoPunch;
    double cavityVolume_ = 0.0;
    Vec3 footprintMin_, footprintMax_;  ///< the table's extent in its own frame (x, y used)
    double meanMass_ = 0.0, meanDiameter_ = 0.0, gravity_ = 9.81;
    DieFillState state_;
};

/// The fraction of a ball's volume inside an axis-aligned box: the product over the three axes
/// of the exact fraction between two parallel planes (spherical caps). Exact for a ball cut by
/// at most one pair of planes; at the box's edges and corners a close approximation.
double sphereFractionInBox(const Vec3& centre, double radius, const Vec3& lo, const Vec3& hi);

/// ∫ H(φ) dV over the part of `boxMin..boxMax` below z = top, with H the unit step smoothed
/// over one voxel (H = clamp(½ + φ/h, 0, 1)), sampled at the grid's voxel centres: the free
/// volume of a die cavity, second-order accurate in the voxel size.
double integrateFreeVolume(const WallShape& die, const RigidPose& pose, const Vec3& boxMin,
                           const Vec3& boxMax, double top);

}  // namespace sdfdem
