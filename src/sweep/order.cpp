// The order in which pending cells run (docs/sweep.md, "MPI: how cells are
// distributed"): largest estimated cost first, ties in index order, as a
// mapping from a position to a cell rather than a list of the cells, so
// that a grid of 10^9 cells costs nothing before it runs.
#include <algorithm>
#include <numeric>

#include "sweep.hpp"

namespace rover_sweep {

// The cost of a cell depends only on its policy, so the order is: the
// groups of policies of equal cost, the most costly first; within a group,
// its cells in index order (per combination: its policies ascending, then
// the seeds), the done ones skipped.
PendingCells::PendingCells(const Spec &spec, DoneSet done) : done_(std::move(done)) {
    policy_count_ = spec.policies.size();
    seed_count_ = spec.seeds.size();
    const std::uint64_t combos = spec.combo_count();
    std::vector<std::size_t> order(spec.policies.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    auto cost = [&](std::size_t p) {
        Cell c;
        c.policy = p;
        return spec.cost(c);
    };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
    std::vector<std::size_t> group_of(spec.policies.size());
    std::vector<std::size_t> rank_in_group(spec.policies.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
        if (k == 0 || cost(order[k]) != cost(order[k - 1])) groups_.emplace_back();
        groups_.back().policies.push_back(order[k]);
    }
    for (std::size_t g = 0; g < groups_.size(); ++g) {
        Group &gr = groups_[g];
        std::sort(gr.policies.begin(), gr.policies.end());
        for (std::size_t r = 0; r < gr.policies.size(); ++r) {
            group_of[gr.policies[r]] = g;
            rank_in_group[gr.policies[r]] = r;
        }
        gr.cells = combos * gr.policies.size() * seed_count_;
    }
    // done_ is sorted by index, and within a group position grows with the
    // index: each group's list comes out sorted.
    for (std::uint64_t i : done_) {
        if (i >= spec.cell_count()) continue;
        const std::uint64_t seed = i % seed_count_;
        const std::uint64_t policy = (i / seed_count_) % policy_count_;
        const std::uint64_t combo = i / seed_count_ / policy_count_;
        Group &gr = groups_[group_of[policy]];
        gr.done.push_back((combo * gr.policies.size() + rank_in_group[policy]) * seed_count_ + seed);
    }
    for (Group &gr : groups_) {
        gr.pending = gr.cells - gr.done.size();
        pending_ += gr.pending;
    }
}

std::uint64_t PendingCells::at(std::uint64_t k) const {
    for (const Group &gr : groups_) {
        if (k >= gr.pending) {
            k -= gr.pending;
            continue;
        }
        // The k-th position of the group not in gr.done: k + j, where j is
        // the number of done positions before it, the first j with
        // done[j] - j > k (done[j] - j counts the pending positions before
        // done[j], and does not decrease).
        std::size_t lo = 0, hi = gr.done.size();
        while (lo < hi) {
            const std::size_t mid = lo + (hi - lo) / 2;
            if (gr.done[mid] - mid <= k) lo = mid + 1;
            else hi = mid;
        }
        const std::uint64_t r = k + lo;
        const std::uint64_t per_combo = gr.policies.size() * seed_count_;
        const std::uint64_t combo = r / per_combo, w = r % per_combo;
        return (combo * policy_count_ + gr.policies[w / seed_count_]) * seed_count_ + w % seed_count_;
    }
    throw SweepError("internal: pending position past the end");
}

PendingCells pending_cells(const Spec &spec, const DoneSet &done) { return PendingCells(spec, done); }

}  // namespace rover_sweep
