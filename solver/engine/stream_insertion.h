// Pouring by rate: an insertion with pattern = "stream" puts a batch of particles into its
// region every batch interval, from its start time on, at a mass rate (kg/s) or a particle
// rate (1/s), until its stop time or its total mass. Each batch is placed only where it
// overlaps neither the particles already there nor the walls; what does not fit (the region is
// still full of the last batch) is owed to the next batch, since each batch tops the delivered
// amount up to what the rate has asked for so far. So any amount can be poured: random
// placement of one batch stops near a volume fraction of 0.3 of the region, but the region
// empties as the powder falls out of it.
//
// Each batch draws from its own random stream (the scenario's seed, the insertion's index and
// the batch's number), and StreamState is all a stream remembers between batches: a run
// restarted from a checkpoint pours exactly the batches the uninterrupted run would have.
//
// Example:
//   const double dt = streamBatchInterval(spec, gravity);   // s between batches
//   StreamState state;
//   while (!state.done && streamBatchTime(spec, dt, state.batches) <= t)
//       for (const NewParticle& p : placeStreamBatch(spec, dt, seed, k, density, obstacles,
//                                                    state))
//           ...;   // add p
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "solver/engine/insertion.h"

namespace sdfdem {

/// What a stream has poured so far; checkpointed with the state.
struct StreamState {
    std::uint64_t batches = 0;    ///< batches placed
    std::uint64_t particles = 0;  ///< particles placed
    double mass = 0.0;            ///< kg placed
    std::uint64_t idle = 0;       ///< consecutive batches that placed nothing
    bool done = false;
};

/// A stream whose region stays full for this many batches in a row ends (with a warning):
/// without a stop time it would otherwise wait for room forever.
constexpr std::uint64_t kStreamMaxIdleBatches = 100;

/// The time between batches: the stream's batch_interval, or else the time a particle
/// released in the region with the stream's velocity takes to fall through the region's
/// height under gravity, h = v₀ t + ½ g t², so that a batch has left the region (and room is
/// free) when the next comes. Throws UsageError when there is no gravity along which the
/// particles leave and no batch_interval.
/// @param gravity  m/s², the scenario's
double streamBatchInterval(const InsertionSpec& spec, const Vec3& gravity);

/// When batch `b` is due: start + b · interval.
double streamBatchTime(const InsertionSpec& spec, double interval, std::uint64_t b);

/// Places batch `state.batches` and advances `state` (done once the total mass is reached,
/// at the last batch before the stop time, or after kStreamMaxIdleBatches idle batches).
/// @param warn  receives a warning when the stream ends with less than its rate asked for
std::vector<NewParticle> placeStreamBatch(const InsertionSpec& spec, double interval,
                                          std::uint64_t seed, std::size_t index, double density,
                                          const InsertionObstacles& obstacles, StreamState& state,
                                          const std::function<void(const std::string&)>& warn);

}  // namespace sdfdem
