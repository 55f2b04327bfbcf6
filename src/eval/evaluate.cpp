#include "eval/evaluate.hpp"

#include <algorithm>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "util/parallel.hpp"
#include "util/error.hpp"

namespace rover {

void Moments::merge(const Moments &o) {
    if (o.n == 0) return;
    if (n == 0) {
        *this = o;
        return;
    }
    double na = static_cast<double>(n), nb = static_cast<double>(o.n);
    double d = o.mean - mean;
    double total = na + nb;
    mean += d * nb / total;
    m2 += o.m2 + d * d * na * nb / total;
    n += o.n;
    min = std::min(min, o.min);
    max = std::max(max, o.max);
}

Summary summarize(const Moments &m) {
    Summary s{};
    s.episodes = m.n;
    s.mean = m.mean;
    s.sd = m.n > 1 ? std::sqrt(m.m2 / static_cast<double>(m.n - 1)) : 0.0;
    s.se = m.n > 0 ? s.sd / std::sqrt(static_cast<double>(m.n)) : 0.0;
    s.min = m.min;
    s.max = m.max;
    return s;
}

namespace {

std::string hex16(std::uint64_t v) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
    return buf;
}

}  // namespace

void check_fits(const Model &m, const Policy &p) {
    if (const auto *sp = std::get_if<SolverPolicy>(&p)) {
        // A solver policy's cells know the variant it was solved for, and
        // nothing else (docs/model.md, "Variants").
        if (sp->lookahead && sp->lookahead->table->model->params.fingerprint() != m.params.fingerprint()) {
            fail(ROVER_E_MISMATCH, "the lookahead policy was solved for a model with fingerprint " +
                                       hex16(sp->lookahead->table->model->params.fingerprint()) +
                                       "; this model's is " + hex16(m.params.fingerprint()));
        }
        const Solution &s = *sp->solution;
        const bool hidden = m.hidden_difficulty != 0;
        if (s.candidates != m.candidate_sites || m.candidate_importance_correlation != s.importance_correlation ||
            s.hidden != hidden || (hidden && s.indication_accuracy != m.difficulty_indication_accuracy)) {
            fail(ROVER_E_MISMATCH,
                 "the solver policy was solved for candidate_sites = " + std::to_string(s.candidates) +
                     ", hidden_difficulty = " + std::to_string(s.hidden ? 1 : 0) +
                     (s.hidden ? ", difficulty_indication_accuracy = " + format_double(s.indication_accuracy) : "") +
                     ", candidate_importance_correlation = " + format_double(s.importance_correlation) +
                     "; the model has " + std::to_string(m.candidate_sites) +
                     ", " + std::to_string(hidden ? 1 : 0) +
                     (hidden ? ", " + format_double(m.difficulty_indication_accuracy) : "") + ", " +
                     format_double(m.candidate_importance_correlation));
        }
    }
    const Abstraction *a = policy_abstraction(p);
    if (a && !a->fits(m)) {
        fail(ROVER_E_MISMATCH,
             "the policy's abstraction was made for day_length " + format_double(a->day_length) +
                 ", battery_capacity " + format_double(a->battery_capacity) + ", storage_capacity " +
                 std::to_string(a->storage_capacity) + "; the model has " + format_double(m.day_length) + ", " +
                 format_double(m.battery_capacity) + ", " + std::to_string(m.storage_capacity));
    }
}

namespace {

// Block boundaries depend on the episode count only.
std::uint64_t block_size(std::uint64_t episodes) { return std::max<std::uint64_t>(256, (episodes + 4095) / 4096); }

// The episodes done, told to an EvalProgress one block at a time.
class ProgressCount {
public:
    ProgressCount(const EvalProgress *fn, std::uint64_t total) : fn_(fn), total_(total) {}
    void add(std::uint64_t n) {
        if (!fn_) return;
        std::lock_guard<std::mutex> lock(mutex_);
        done_ += n;
        if (!(*fn_)(done_, total_)) fail(ROVER_E_CANCELLED, "the progress callback asked to stop the evaluation");
    }

private:
    const EvalProgress *fn_;
    std::mutex mutex_;
    std::uint64_t done_ = 0, total_;
};

template <class Pol>
Summary evaluate_with(const ModelPtr &model, const Pol &policy, std::uint64_t episodes, std::uint64_t seed,
                      unsigned threads, double *returns, std::uint64_t first, const EvalProgress *progress) {
    const std::uint64_t block = block_size(episodes);
    const std::uint64_t blocks = (episodes + block - 1) / block;
    std::vector<Moments> parts(blocks);
    ProgressCount count(progress, episodes);
    parallel_blocks(blocks, resolve_threads(threads), [&](std::uint64_t b) {
        Simulator sim(model);
        Moments m;
        const std::uint64_t end = std::min(episodes, (b + 1) * block);
        for (std::uint64_t e = b * block; e < end; ++e) {
            double g = run_episode(sim, policy, seed, first + e);
            if (returns) returns[e] = g;
            m.add(g);
        }
        parts[b] = m;
        count.add(end - b * block);
    });
    Moments all;
    for (const Moments &m : parts) all.merge(m);
    return summarize(all);
}

struct PairedMoments {
    Moments a, b, d;
};

template <class PolA, class PolB>
PairedSummary evaluate_pair_with(const ModelPtr &model, const PolA &pa, const PolB &pb, std::uint64_t episodes,
                                 std::uint64_t seed, unsigned threads, std::uint64_t first) {
    const std::uint64_t block = block_size(episodes);
    const std::uint64_t blocks = (episodes + block - 1) / block;
    std::vector<PairedMoments> parts(blocks);
    parallel_blocks(blocks, resolve_threads(threads), [&](std::uint64_t b) {
        Simulator sim(model);
        PairedMoments m;
        const std::uint64_t end = std::min(episodes, (b + 1) * block);
        for (std::uint64_t e = b * block; e < end; ++e) {
            double ga = run_episode(sim, pa, seed, first + e);
            double gb = run_episode(sim, pb, seed, first + e);
            m.a.add(ga);
            m.b.add(gb);
            m.d.add(ga - gb);
        }
        parts[b] = m;
    });
    PairedMoments all;
    for (const PairedMoments &m : parts) {
        all.a.merge(m.a);
        all.b.merge(m.b);
        all.d.merge(m.d);
    }
    return PairedSummary{summarize(all.a), summarize(all.b), summarize(all.d)};
}

}  // namespace

Summary evaluate(const ModelPtr &model, const Policy &policy, std::uint64_t episodes, std::uint64_t seed,
                 unsigned threads, double *returns, std::uint64_t first, const EvalProgress *progress) {
    check_fits(*model, policy);
    return std::visit(
        [&](const auto &p) { return evaluate_with(model, p, episodes, seed, threads, returns, first, progress); },
        policy);
}

PairedSummary evaluate_paired(const ModelPtr &model, const Policy &a, const Policy &b, std::uint64_t episodes,
                              std::uint64_t seed, unsigned threads, std::uint64_t first) {
    check_fits(*model, a);
    check_fits(*model, b);
    return std::visit(
        [&](const auto &pa, const auto &pb) {
            return evaluate_pair_with(model, pa, pb, episodes, seed, threads, first);
        },
        a, b);
}

}  // namespace rover
