// Cutting the ranks' blocks by how fast each rank works, not only by what its blocks weigh.
//
// The blocks are cut between the ranks so that their weights (particles, pair and wall contact
// candidates: Simulation::shareBlocks) are even. Even weights need not finish together: one
// machine's CPUs can run at different clocks, one node can be busier than another, and a
// block's weight only estimates its cost. The slowest rank's lateness is every other rank's
// wait in the next collective. So every `checkEvery` steps the ranks compare what each did:
// its busy time t_r (the seconds on its own blocks, collectives excluded) and the weight W_r it
// advanced. A rank's speed is
//
//     s_r = W_r / t_r                       (weight a second),
//
// and a cut that gives rank r the share s_r / Σ_q s_q of the weight W makes every busy time
// W / Σ_q s_q: even. When the busy times measured differ by more than `threshold` (the
// largest over the mean), the cut by speeds predicts them closer, and what it would save the
// slowest rank over one more window like the last, t_max (1 − predicted / measured), is at
// least twice what the last cut cost (a gather of the state and new lists: measured, the
// slowest rank's), the ranks cut again at once; every later rebuild cuts by the speeds last
// measured. The cost rule keeps the ranks from chasing a moment's noise with cuts that cost
// more than the wait they remove.
//
// The result does not depend on the cut (a block computes the same arithmetic whichever rank
// holds it), so timings move work between ranks, never results: the state stays bit-identical
// for any number of ranks and threads. And every rank decides from the same gathered bytes by
// the same arithmetic, so all of them make the same cuts.
//
// Example (what Simulation does every step on ranks):
//   RankBalance balance;
//   balance.addBusy(seconds, myBlocksWeight);              // after the force pass
//   if (balance.checkDue(step)) {
//       const double measured = balance.compare(ranks);    // collective
//       const auto cut = rankShares(weights, balance.speeds());
//       if (balance.worthCutting(measured, predictedImbalance(weights, cut, balance.speeds())))
//           ...                                            // share the state, take the cut
//   }
#pragma once

#include <cstdint>
#include <vector>

#include "solver/engine/rank_group.h"

namespace sdfdem {

struct RankBalanceOptions {
    /// Steps between two comparisons of the ranks' busy times (0: never compare).
    std::uint32_t checkEvery = 100;
    /// Cut again when the largest busy time over the mean passes this and the new cut predicts
    /// less; 0 cuts again at every comparison (for tests: a cut that changes often).
    double threshold = 1.05;
    /// Busy seconds the slowest rank must have gathered before a comparison judges speeds;
    /// shorter windows go on accumulating.
    double leastSeconds = 2e-3;
};

class RankBalance {
  public:
    explicit RankBalance(const RankBalanceOptions& options = {}) : options_(options) {}

    const RankBalanceOptions& options() const { return options_; }
    void setOptions(const RankBalanceOptions& options) { options_ = options; }

    /// Adds `seconds` this rank spent on its own blocks, and the weight they had.
    void addBusy(double seconds, double weight) {
        busySeconds_ += seconds;
        work_ += weight;
    }
    /// Adds busy seconds alone (work whose weight an earlier addBusy counted).
    void addBusySeconds(double seconds) { busySeconds_ += seconds; }

    bool checkDue(std::uint64_t step) const {
        return options_.checkEvery > 0 && step % options_.checkEvery == 0;
    }

    /// Collective: every rank's busy seconds and work since the last comparison that judged,
    /// and the seconds of its last cut (one allGather of 24 bytes a rank). When the slowest rank
    /// has at least leastSeconds, updates speeds() and returns the busy imbalance measured (the
    /// largest busy time over the mean, ≥ 1); otherwise keeps accumulating and returns 0.
    double compare(const RankGroup& ranks);

    /// The ranks' speeds (weight a second, relative: their mean is 1), or empty before any
    /// comparison judged. A rank that did no work gets the mean of the others.
    const std::vector<double>& speeds() const { return speeds_; }

    /// Whether to cut again now, from the busy imbalance measured and the one the cut by
    /// speeds predicts, against what the last cut cost (countCut).
    bool worthCutting(double measured, double predicted) const;

    /// Counts a cut made by worthCutting's answer, which took this rank `seconds`; the next
    /// comparison tells every rank the slowest rank's.
    void countCut(double seconds) {
        ++cuts_;
        cutSeconds_ = seconds;
    }

    struct Report {
        std::uint64_t comparisons = 0;  ///< comparisons that judged
        std::uint64_t cuts = 0;         ///< cuts made between rebuilds
        double meanBusyImbalance = 1.0, maxBusyImbalance = 1.0;
    };
    Report report() const;

  private:
    RankBalanceOptions options_;
    double busySeconds_ = 0.0, work_ = 0.0, cutSeconds_ = 0.0;
    double window_ = 0.0;   ///< the slowest busy time of the last window judged
    double cutCost_ = 0.0;  ///< the last cut's seconds, the slowest rank's
    std::vector<double> speeds_;
    std::uint64_t comparisons_ = 0, cuts_ = 0;
    double imbalanceSum_ = 0.0, imbalanceMax_ = 1.0;
};

/// The largest busy time over the mean that `shares` would give ranks of these speeds: the
/// largest W_r / s_r over the mean of them, W_r the weight of rank r's blocks. With equal
/// speeds, the largest weight over the mean.
///
/// @param weights  one per block
/// @param shares   one range per rank (rankShares)
/// @param speeds   one per rank, > 0; empty: equal
double predictedImbalance(const std::vector<std::uint64_t>& weights,
                          const std::vector<BlockRange>& shares, const std::vector<double>& speeds);

}  // namespace sdfdem
