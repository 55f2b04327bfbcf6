// Fixed-work driver for instruction counting, allocation counting and
// behaviour fingerprints (tests/bench/hotpath_check.sh runs it).
//
//   rover_bench_probe MODE N [THREADS]
//
// MODE is one of step, capi-step, episode, investigate, learn, eval, batch:
// the work runs inside a noinline function named measured_<mode>, so that
// valgrind --tool=callgrind --toggle-collect='measured_*' counts exactly
// the N iterations (Ir / N is the instruction cost of one iteration).
//
//   rover_bench_probe speedup P [EPISODES]
//                                  P interleaved pairs of rover_evaluate on 1
//                                  and 2 threads (order alternating): wall and
//                                  process-CPU times, median speedup, whether
//                                  the results are identical (JSON)
//   rover_bench_probe alloc        allocations per iteration of every hot path
//   rover_bench_probe fingerprint  hashes of evaluation returns (threads 1, 2,
//                                  3, 8), of a learner's Q table and visits,
//                                  and of batch outputs: compare before/after
//                                  an optimisation to prove bit-identity
#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <ctime>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "eval/evaluate.hpp"
#include "learn/learner.hpp"
#include "policy/abstraction.hpp"
#include "policy/policy.hpp"
#include "rover-mdp/rover.h"
#include "sim/simulator.hpp"

using namespace rover;
using rover_bench::allocations;
using rover_bench::kActionCount;
using rover_bench::kActions;

namespace {

volatile double g_sink;

const ModelPtr &default_model() {
    static const ModelPtr m = make_model(Params());
    return m;
}

std::uint64_t fnv(const void *p, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
    const auto *c = static_cast<const unsigned char *>(p);
    for (std::size_t i = 0; i < n; ++i) {
        h ^= c[i];
        h *= 1099511628211ull;
    }
    return h;
}

__attribute__((noinline)) double measured_step(Simulator &sim, std::uint64_t n) {
    double sum = 0.0;
    std::uint64_t episode = 0;
    for (std::uint64_t i = 0; i < n; ++i) {
        sum += sim.step(static_cast<Action>(kActions.a[i & (kActionCount - 1)]));
        if (sim.done()) sim.reset(1, ++episode);
    }
    return sum;
}

__attribute__((noinline)) double measured_capi_step(rover_sim *sim, std::uint64_t n) {
    double sum = 0.0;
    for (std::uint64_t i = 0; i < n; ++i) {
        double r;
        int done;
        rover_sim_step(sim, kActions.a[i & (kActionCount - 1)], &r, &done);
        sum += r;
        if (done) rover_sim_reset_next(sim);
    }
    return sum;
}

__attribute__((noinline)) double measured_episode(Simulator &sim, std::uint64_t n) {
    const ThresholdPolicy p{3};
    double sum = 0.0;
    for (std::uint64_t e = 0; e < n; ++e) sum += run_episode(sim, p, 1, e);
    return sum;
}

__attribute__((noinline)) double measured_investigate(Simulator &sim, std::uint64_t n) {
    double sum = 0.0;
    std::uint64_t episode = 0;
    for (std::uint64_t i = 0; i < n; ++i) {
        sum += sim.investigate();
        if (!sim.done()) sum += sim.leave();
        if (sim.done()) sim.reset(1, ++episode);
    }
    return sum;
}

__attribute__((noinline)) double measured_learn(Learner &l, std::uint64_t n) {
    double sum = 0.0;
    for (std::uint64_t i = 0; i < n; ++i) sum += l.learn_episode();
    return sum;
}

__attribute__((noinline)) double measured_eval(std::uint64_t n, unsigned threads) {
    return evaluate(default_model(), Policy{ThresholdPolicy{3}}, n, 1, threads, nullptr).mean;
}

struct Batch {
    rover_model *model = nullptr;
    rover_abstraction *abs = nullptr;
    rover_batch *b = nullptr;
    static constexpr std::size_t n = 256;
    std::vector<double> obs = std::vector<double>(n * ROVER_OBS_SIZE), rewards = std::vector<double>(n),
                        returns = std::vector<double>(n);
    std::vector<std::int64_t> states = std::vector<std::int64_t>(n);
    std::vector<std::uint8_t> term = std::vector<std::uint8_t>(n);
    std::vector<std::int32_t> actions = std::vector<std::int32_t>(kActionCount + n);
    explicit Batch(int mode) {
        if (rover_model_create(&model) || rover_abstraction_create(&abs, model, 6, 1, 1, 1) ||
            rover_batch_create(&b, model, abs, n, mode) ||
            rover_batch_reset(b, 1, obs.data(), obs.size(), states.data(), states.size())) {
            std::fprintf(stderr, "batch setup failed: %s\n", rover_last_error());
            std::exit(1);
        }
        for (std::size_t i = 0; i < actions.size(); ++i) {
            int a = kActions.a[i % kActionCount];
            actions[i] = mode == ROVER_BATCH_CHOICE ? (a & 1) : a;
        }
    }
    ~Batch() {
        rover_batch_destroy(b);
        rover_abstraction_destroy(abs);
        rover_model_destroy(model);
    }
};

__attribute__((noinline)) double measured_batch(Batch &bt, std::uint64_t n) {
    std::size_t off = 0;
    double sum = 0.0;
    for (std::uint64_t i = 0; i < n; ++i) {
        rover_batch_step(bt.b, bt.actions.data() + off, Batch::n, bt.obs.data(), bt.states.data(), bt.rewards.data(),
                         bt.term.data(), bt.returns.data());
        off = (off + 37) & (kActionCount - 1);
        sum += bt.rewards[0];
    }
    return sum;
}

int run_mode(const std::string &mode, std::uint64_t n, unsigned threads) {
    const ModelPtr &m = default_model();
    double r = 0.0;
    if (mode == "step") {
        Simulator sim(m, 1);
        r = measured_step(sim, n);
    } else if (mode == "capi-step") {
        rover_model *cm;
        rover_sim *sim;
        if (rover_model_create(&cm) || rover_sim_create(&sim, cm, 1)) return 1;
        r = measured_capi_step(sim, n);
        rover_sim_destroy(sim);
        rover_model_destroy(cm);
    } else if (mode == "episode") {
        Simulator sim(m, 1);
        r = measured_episode(sim, n);
    } else if (mode == "investigate") {
        Simulator sim(m, 1);
        r = measured_investigate(sim, n);
    } else if (mode == "learn") {
        Learner l(m, Abstraction(*m, 6, 1, 1, 1), 1);
        r = measured_learn(l, n);
    } else if (mode == "eval") {
        r = measured_eval(n, threads);
    } else if (mode == "batch" || mode == "batch-choice") {
        Batch bt(mode == "batch" ? ROVER_BATCH_PRIMITIVE : ROVER_BATCH_CHOICE);
        r = measured_batch(bt, n);
    } else {
        std::fprintf(stderr, "unknown mode %s\n", mode.c_str());
        return 2;
    }
    g_sink = r;
    std::printf("%s %" PRIu64 " done (checksum %a)\n", mode.c_str(), n, r);
    return 0;
}

// Allocations per iteration of each hot path, after a warm-up (first-touch
// growth of reusable buffers is not per-iteration work).
int run_alloc() {
    const ModelPtr &m = default_model();
    constexpr std::uint64_t kWarm = 1000, kN = 100000;
    struct Row {
        const char *name;
        std::uint64_t allocs, iters;
    };
    std::vector<Row> rows;
    rows.reserve(16);
    auto measure = [&](const char *name, auto &&fn) {
        fn(kWarm);
        std::uint64_t a0 = allocations();
        fn(kN);
        rows.push_back({name, allocations() - a0, kN});
    };
    {
        Simulator sim(m, 1);
        measure("Simulator::step (+reset when done)", [&](std::uint64_t n) { g_sink = measured_step(sim, n); });
        measure("run_episode, threshold 3", [&](std::uint64_t n) { g_sink = measured_episode(sim, n); });
        measure("investigate + leave", [&](std::uint64_t n) { g_sink = measured_investigate(sim, n); });
    }
    {
        Learner l(m, Abstraction(*m, 6, 1, 1, 1), 1);
        measure("Learner::learn_episode", [&](std::uint64_t n) { g_sink = measured_learn(l, n); });
    }
    {
        rover_model *cm;
        rover_sim *sim;
        if (rover_model_create(&cm) || rover_sim_create(&sim, cm, 1)) return 1;
        measure("rover_sim_step (+reset_next)", [&](std::uint64_t n) { g_sink = measured_capi_step(sim, n); });
        rover_sim_destroy(sim);
        rover_model_destroy(cm);
    }
    {
        Batch bt(ROVER_BATCH_PRIMITIVE);
        measure("rover_batch_step x256", [&](std::uint64_t n) { g_sink = measured_batch(bt, n / 100); });
        rows.back().iters = kN / 100;
    }
    {
        // An evaluation allocates per call (one Moments per block, a thread
        // pool); report per episode to show it is not per-episode work.
        std::uint64_t a0 = allocations();
        g_sink = measured_eval(1000000, 1);
        rows.push_back({"rover::evaluate 1M episodes, 1 thread (per episode)", allocations() - a0, 1000000});
        a0 = allocations();
        g_sink = measured_eval(1000000, 2);
        rows.push_back({"rover::evaluate 1M episodes, 2 threads (per episode)", allocations() - a0, 1000000});
    }
    std::printf("| hot path | operator new calls | iterations | per iteration |\n|---|---:|---:|---:|\n");
    int bad = 0;
    for (const Row &r : rows) {
        std::printf("| %s | %" PRIu64 " | %" PRIu64 " | %.6f |\n", r.name, r.allocs, r.iters,
                    static_cast<double>(r.allocs) / static_cast<double>(r.iters));
        if (std::strstr(r.name, "evaluate") == nullptr && r.allocs != 0) bad = 1;
    }
    std::printf("per-step/per-episode allocations: %s\n", bad ? "FOUND" : "none");
    return bad;
}

int run_fingerprint() {
    const ModelPtr &m = default_model();
    constexpr std::uint64_t kE = 200000;
    std::vector<double> ret(kE);
    std::uint64_t h1 = 0;
    int bad = 0;
    for (int t = 0; t <= 10; ++t) {
        for (unsigned threads : {1u, 2u, 3u, 8u}) {
            Summary s = evaluate(m, Policy{ThresholdPolicy{t}}, kE, 1, threads, ret.data());
            std::uint64_t h = fnv(ret.data(), ret.size() * sizeof(double));
            h = fnv(&s, sizeof s, h);
            if (threads == 1) {
                h1 = h;
                std::printf("evaluate threshold %2d, %" PRIu64 " episodes: mean %.17g sd %.17g hash %016" PRIx64 "\n", t,
                            kE, s.mean, s.sd, h);
            } else if (h != h1) {
                std::printf("  threads %u DIFFER (hash %016" PRIx64 ")\n", threads, h);
                bad = 1;
            }
        }
    }
    std::printf("evaluation results identical for threads 1, 2, 3, 8: %s\n", bad ? "NO" : "yes");
    {
        Learner l(m, Abstraction(*m, 6, 1, 1, 1), 1);
        double sum = 0.0;
        for (int i = 0; i < 100000; ++i) sum += l.learn_episode();
        std::uint64_t h = fnv(l.q.data(), static_cast<std::size_t>(l.q.size()) * sizeof(double));
        h = fnv(l.visits.data(), static_cast<std::size_t>(l.visits.size()) * sizeof(std::uint64_t), h);
        std::printf("learner 100000 episodes (6 time bins): return sum %.17g, Q+visits hash %016" PRIx64 "\n", sum, h);
    }
    {
        Learner l(m, Abstraction(*m, 4, 3, 2, 3), 7);
        for (int i = 0; i < 50000; ++i) l.learn_episode();
        std::uint64_t h = fnv(l.q.data(), static_cast<std::size_t>(l.q.size()) * sizeof(double));
        h = fnv(l.visits.data(), static_cast<std::size_t>(l.visits.size()) * sizeof(std::uint64_t), h);
        std::printf("learner 50000 episodes (4x3x2x3 bins): Q+visits hash %016" PRIx64 "\n", h);
    }
    for (int mode : {ROVER_BATCH_PRIMITIVE, ROVER_BATCH_CHOICE}) {
        Batch bt(mode);
        std::uint64_t h = 1469598103934665603ull;
        std::size_t off = 0;
        for (int i = 0; i < 2000; ++i) {
            rover_batch_step(bt.b, bt.actions.data() + off, Batch::n, bt.obs.data(), bt.states.data(), bt.rewards.data(),
                             bt.term.data(), bt.returns.data());
            off = (off + 37) & (kActionCount - 1);
            h = fnv(bt.obs.data(), bt.obs.size() * sizeof(double), h);
            h = fnv(bt.states.data(), bt.states.size() * sizeof(std::int64_t), h);
            h = fnv(bt.rewards.data(), bt.rewards.size() * sizeof(double), h);
            h = fnv(bt.term.data(), bt.term.size(), h);
            h = fnv(bt.returns.data(), bt.returns.size() * sizeof(double), h);
        }
        std::printf("batch (mode %d) 2000 steps x 256: outputs hash %016" PRIx64 "\n", mode, h);
    }
    {
        rover_model *cm;
        rover_sim *sim;
        if (rover_model_create(&cm) || rover_sim_create(&sim, cm, 1)) return 1;
        std::uint64_t h = 1469598103934665603ull;
        for (std::uint64_t i = 0; i < 200000; ++i) {
            double r;
            int done;
            rover_sim_step(sim, kActions.a[i & (kActionCount - 1)], &r, &done);
            h = fnv(&r, sizeof r, h);
            if (done) rover_sim_reset_next(sim);
        }
        std::printf("rover_sim_step 200000 steps: rewards hash %016" PRIx64 "\n", h);
        rover_sim_destroy(sim);
        rover_model_destroy(cm);
    }
    return bad;
}

double process_cpu_seconds() {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median_of(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int run_speedup(int pairs, std::uint64_t episodes) {
    rover_model *cm;
    rover_policy *p;
    if (rover_model_create(&cm) || rover_policy_create_threshold(&p, 3)) return 1;
    auto run = [&](unsigned threads, double &wall, double &cpu, rover_summary &s) {
        const double c0 = process_cpu_seconds();
        const auto t0 = std::chrono::steady_clock::now();
        int rc = rover_evaluate(cm, p, episodes, 1, threads, &s, nullptr, 0);
        wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        cpu = process_cpu_seconds() - c0;
        return rc;
    };
    rover_summary ref{}, s{};
    double w, c;
    if (run(1, w, c, ref)) return 1;  // warm-up, and the reference result
    std::vector<double> w1, w2, c1, c2, speedup, work;
    bool identical = true;
    std::printf("{\n  \"episodes\": %" PRIu64 ",\n  \"pairs\": [\n", episodes);
    for (int i = 0; i < pairs; ++i) {
        double a_w, a_c, b_w, b_c;
        if (i % 2 == 0) {
            if (run(1, a_w, a_c, s)) return 1;
            identical = identical && std::memcmp(&s, &ref, sizeof s) == 0;
            if (run(2, b_w, b_c, s)) return 1;
        } else {
            if (run(2, b_w, b_c, s)) return 1;
            identical = identical && std::memcmp(&s, &ref, sizeof s) == 0;
            if (run(1, a_w, a_c, s)) return 1;
        }
        identical = identical && std::memcmp(&s, &ref, sizeof s) == 0;
        w1.push_back(a_w);
        w2.push_back(b_w);
        c1.push_back(a_c);
        c2.push_back(b_c);
        speedup.push_back(a_w / b_w);
        work.push_back(b_c / a_c);
        std::printf("    {\"wall_1\": %.6f, \"wall_2\": %.6f, \"cpu_1\": %.6f, \"cpu_2\": %.6f, \"speedup\": %.4f}%s\n", a_w,
                    b_w, a_c, b_c, a_w / b_w, i + 1 < pairs ? "," : "");
    }
    std::printf("  ],\n  \"median_wall_1\": %.6f,\n  \"median_wall_2\": %.6f,\n", median_of(w1), median_of(w2));
    std::printf("  \"median_cpu_1\": %.6f,\n  \"median_cpu_2\": %.6f,\n", median_of(c1), median_of(c2));
    std::printf("  \"median_speedup\": %.4f,\n  \"median_work_ratio\": %.4f,\n", median_of(speedup), median_of(work));
    std::printf("  \"mean\": %.17g,\n  \"identical\": %s\n}\n", ref.mean, identical ? "true" : "false");
    rover_policy_destroy(p);
    rover_model_destroy(cm);
    return identical ? 0 : 1;
}

}  // namespace

int main(int argc, char **argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: rover_bench_probe MODE N [THREADS] | alloc | fingerprint\n");
        return 2;
    }
    std::string mode = argv[1];
    if (mode == "alloc") return run_alloc();
    if (mode == "fingerprint") return run_fingerprint();
    if (mode == "speedup") {
        int pairs = argc > 2 ? std::atoi(argv[2]) : 5;
        std::uint64_t e = argc > 3 ? std::strtoull(argv[3], nullptr, 10) : 1000000;
        return run_speedup(pairs < 1 ? 1 : pairs, e);
    }
    if (argc < 3) return 2;
    std::uint64_t n = std::strtoull(argv[2], nullptr, 10);
    unsigned threads = argc > 3 ? static_cast<unsigned>(std::strtoul(argv[3], nullptr, 10)) : 1;
    return run_mode(mode, n, threads);
}
