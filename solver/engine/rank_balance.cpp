#include "solver/engine/rank_balance.h"

#include <algorithm>
#include <cstring>

namespace sdfdem {

namespace {

/// What one rank tells the others at a comparison.
struct BusyRecord {
    double seconds, work, cutSeconds;
};

}  // namespace

double RankBalance::compare(const RankGroup& ranks) {
    const std::size_t p = static_cast<std::size_t>(ranks.size());
    std::vector<char> mine(sizeof(BusyRecord)), all;
    const BusyRecord own{busySeconds_, work_, cutSeconds_};
    std::memcpy(mine.data(), &own, sizeof own);
    ranks.allGather(mine, all, std::vector<std::size_t>(p, sizeof(BusyRecord)));
    std::vector<BusyRecord> busy(p);
    std::memcpy(busy.data(), all.data(), p * sizeof(BusyRecord));

    double slowest = 0.0, sum = 0.0, cutCost = 0.0;
    for (const BusyRecord& b : busy) {
        slowest = std::max(slowest, b.seconds);
        sum += b.seconds;
        cutCost = std::max(cutCost, b.cutSeconds);
    }
    cutCost_ = cutCost;
    if (slowest < options_.leastSeconds) return 0.0;  // too little to judge: go on counting
    busySeconds_ = work_ = 0.0;
    window_ = slowest;

    // s_r = W_r / t_r, for the ranks that did work; the others get the mean of those.
    std::vector<double> speeds(p, 0.0);
    double known = 0.0;
    std::size_t knownCount = 0;
    for (std::size_t r = 0; r < p; ++r)
        if (busy[r].seconds > 0.0 && busy[r].work > 0.0) {
            speeds[r] = busy[r].work / busy[r].seconds;
            known += speeds[r];
            ++knownCount;
        }
    const double imbalance = slowest * static_cast<double>(p) / sum;
    ++comparisons_;
    imbalanceSum_ += imbalance;
    imbalanceMax_ = std::max(imbalanceMax_, imbalance);
    if (knownCount == 0) return imbalance;
    const double mean = known / static_cast<double>(knownCount);
    for (double& s : speeds) {
        // Relative to the mean; a rank whose work was only overhead (a few particles) would
        // measure a speed near 0 and get nothing, so none is taken below a quarter or above
        // four times the mean.
        s = s > 0.0 ? std::clamp(s / mean, 0.25, 4.0) : 1.0;
    }
    speeds_ = std::move(speeds);
    return imbalance;
}

bool RankBalance::worthCutting(double measured, double predicted) const {
    if (measured <= 0.0) return false;  // nothing judged
    if (options_.threshold <= 0.0) return true;
    // Worth a gather of the state only when the ranks wait noticeably, the new cut would take
    // away at least a fifth of that wait, and one more window like the last would save the
    // slowest rank twice what the last cut cost.
    const double saving = window_ * (1.0 - predicted / measured);
    return measured > options_.threshold && predicted - 1.0 < 0.8 * (measured - 1.0) &&
           saving >= 2.0 * cutCost_;
}

RankBalance::Report RankBalance::report() const {
    Report r;
    r.comparisons = comparisons_;
    r.cuts = cuts_;
    if (comparisons_ > 0) {
        r.meanBusyImbalance = imbalanceSum_ / static_cast<double>(comparisons_);
        r.maxBusyImbalance = imbalanceMax_;
    }
    return r;
}

double predictedImbalance(const std::vector<std::uint64_t>& weights,
                          const std::vector<BlockRange>& shares,
                          const std::vector<double>& speeds) {
    double largest = 0.0, sum = 0.0;
    for (std::size_t r = 0; r < shares.size(); ++r) {
        std::uint64_t w = 0;
        for (std::uint32_t b = shares[r].first; b < shares[r].last; ++b) w += weights[b];
        const double t = static_cast<double>(w) / (speeds.empty() ? 1.0 : speeds[r]);
        largest = std::max(largest, t);
        sum += t;
    }
    return sum > 0.0 ? largest * static_cast<double>(shares.size()) / sum : 1.0;
}

}  // namespace sdfdem
