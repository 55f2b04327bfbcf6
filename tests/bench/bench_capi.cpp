// Benchmarks of the public C API, linked against the shared library
// librover-mdp.so exactly as an application would be (calls go through the
// PLT; nothing is inlined across the ABI).
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "alloc_counter.hpp"
#include "rover-mdp/rover.h"

using rover_bench::allocations;
using rover_bench::kActionCount;
using rover_bench::kActions;

namespace {

// Objects shared by the benchmarks, made once.
struct Fixture {
    rover_model *model = nullptr;
    rover_abstraction *abstraction = nullptr;  // the paper's: 6 time bins
    rover_policy *threshold3 = nullptr;
    Fixture() {
        if (rover_model_create(&model) != ROVER_OK ||
            rover_abstraction_create(&abstraction, model, 6, 1, 1, 1) != ROVER_OK ||
            rover_policy_create_threshold(&threshold3, 3) != ROVER_OK) {
            std::fprintf(stderr, "bench_capi: setup failed: %s\n", rover_last_error());
            std::abort();
        }
    }
};

const Fixture &fx() {
    static const Fixture f;
    return f;
}

void report_allocs(benchmark::State &state, std::uint64_t before) {
    state.counters["allocs/iter"] =
        benchmark::Counter(static_cast<double>(allocations() - before), benchmark::Counter::kAvgIterations);
}

bool check(benchmark::State &state, int rc, const char *what) {
    if (rc == ROVER_OK) return true;
    char msg[512];
    std::snprintf(msg, sizeof msg, "%s: %s: %s", what, rover_status_name(rc), rover_last_error());
    state.SkipWithError(msg);
    return false;
}

// rover_sim_step with the same fixed action sequence as BM_Core_Step;
// rover_sim_reset_next when the day ends, inside the timed loop.
void BM_CApi_SimStep(benchmark::State &state) {
    rover_sim *sim = nullptr;
    if (!check(state, rover_sim_create(&sim, fx().model, 1), "rover_sim_create")) return;
    std::uint64_t i = 0, resets = 0;
    double sum = 0.0;
    int bad = 0;
    const std::uint64_t a0 = allocations();
    for (auto _ : state) {
        double r;
        int done;
        bad |= rover_sim_step(sim, kActions.a[i++ & (kActionCount - 1)], &r, &done);
        sum += r;
        if (done) {
            bad |= rover_sim_reset_next(sim);
            ++resets;
        }
    }
    benchmark::DoNotOptimize(sum);
    report_allocs(state, a0);
    state.counters["episodes/step"] = benchmark::Counter(static_cast<double>(resets), benchmark::Counter::kAvgIterations);
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
    if (bad) state.SkipWithError("a call failed");
    rover_sim_destroy(sim);
}
BENCHMARK(BM_CApi_SimStep);

void BM_CApi_SimResetNext(benchmark::State &state) {
    rover_sim *sim = nullptr;
    if (!check(state, rover_sim_create(&sim, fx().model, 1), "rover_sim_create")) return;
    int bad = 0;
    const std::uint64_t a0 = allocations();
    for (auto _ : state) bad |= rover_sim_reset_next(sim);
    report_allocs(state, a0);
    if (bad) state.SkipWithError("a call failed");
    rover_sim_destroy(sim);
}
BENCHMARK(BM_CApi_SimResetNext);

// The investigate macro then the leave decision, as BM_Core_Investigate.
void BM_CApi_SimInvestigate(benchmark::State &state) {
    rover_sim *sim = nullptr;
    if (!check(state, rover_sim_create(&sim, fx().model, 1), "rover_sim_create")) return;
    double sum = 0.0;
    int bad = 0;
    const std::uint64_t a0 = allocations();
    for (auto _ : state) {
        double r;
        int done;
        std::uint32_t n;
        bad |= rover_sim_investigate(sim, &r, &done, &n);
        sum += r;
        if (!done) {
            bad |= rover_sim_decide(sim, ROVER_CHOICE_LEAVE, &r, &done);
            sum += r;
        }
        if (done) bad |= rover_sim_reset_next(sim);
    }
    benchmark::DoNotOptimize(sum);
    report_allocs(state, a0);
    if (bad) state.SkipWithError("a call failed");
    rover_sim_destroy(sim);
}
BENCHMARK(BM_CApi_SimInvestigate);

// One threshold-3 episode through rover_sim_decide (a C caller's own loop).
void BM_CApi_ThresholdEpisodeDecide(benchmark::State &state) {
    rover_sim *sim = nullptr;
    if (!check(state, rover_sim_create(&sim, fx().model, 1), "rover_sim_create")) return;
    std::uint64_t e = 0;
    double sum = 0.0;
    int bad = 0;
    const std::uint64_t a0 = allocations();
    for (auto _ : state) {
        bad |= rover_sim_reset(sim, 1, e++);
        int done = 0;
        double obs[ROVER_OBS_SIZE];
        while (!done) {
            bad |= rover_sim_observe(sim, obs, ROVER_OBS_SIZE);
            int c = obs[ROVER_OBS_IMPORTANCE] >= 3 ? ROVER_CHOICE_INVESTIGATE : ROVER_CHOICE_LEAVE;
            double r;
            bad |= rover_sim_decide(sim, c, &r, &done);
        }
        double g;
        bad |= rover_sim_total_reward(sim, &g);
        sum += g;
    }
    benchmark::DoNotOptimize(sum);
    report_allocs(state, a0);
    if (bad) state.SkipWithError("a call failed");
    rover_sim_destroy(sim);
}
BENCHMARK(BM_CApi_ThresholdEpisodeDecide);

// rover_evaluate of 1,000,000 threshold-3 episodes on 1 and 2 threads. The
// summary of every thread count is compared bit for bit with the 1-thread
// one (and the per-episode returns once, in setup); a difference is an error.
void BM_CApi_Evaluate1M(benchmark::State &state) {
    constexpr std::uint64_t kEpisodes = 1000000;
    const auto threads = static_cast<std::uint32_t>(state.range(0));
    static rover_summary reference;
    static bool have_reference = false;
    static bool returns_identical = false;
    if (!have_reference) {
        std::vector<double> r1(kEpisodes), r2(kEpisodes);
        rover_summary s2;
        if (!check(state, rover_evaluate(fx().model, fx().threshold3, kEpisodes, 1, 1, &reference, r1.data(), kEpisodes),
                   "rover_evaluate") ||
            !check(state, rover_evaluate(fx().model, fx().threshold3, kEpisodes, 1, 2, &s2, r2.data(), kEpisodes),
                   "rover_evaluate"))
            return;
        returns_identical = std::memcmp(r1.data(), r2.data(), kEpisodes * sizeof(double)) == 0 &&
                            std::memcmp(&reference, &s2, sizeof s2) == 0;
        have_reference = true;
    }
    rover_summary s{};
    for (auto _ : state) {
        if (!check(state, rover_evaluate(fx().model, fx().threshold3, kEpisodes, 1, threads, &s, nullptr, 0),
                   "rover_evaluate"))
            return;
    }
    const bool identical = returns_identical && std::memcmp(&s, &reference, sizeof s) == 0;
    state.counters["identical"] = identical ? 1 : 0;
    state.counters["mean"] = s.mean;
    state.counters["threads"] = threads;
    if (!identical) state.SkipWithError("results differ from the 1-thread evaluation");
}
BENCHMARK(BM_CApi_Evaluate1M)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// rover_learner_run of 1,000,000 episodes with the paper's settings and
// abstraction, single-threaded (the learner has no threads), no progress
// callback. A fresh learner per repetition.
void BM_CApi_LearnerRun1M(benchmark::State &state) {
    rover_learner *l = nullptr;
    if (!check(state, rover_learner_create(&l, fx().model, fx().abstraction, 1), "rover_learner_create")) return;
    for (auto _ : state) {
        if (!check(state, rover_learner_run(l, 1000000), "rover_learner_run")) break;
    }
    std::uint64_t n = 0;
    rover_learner_episodes(l, &n);
    state.counters["episodes"] = static_cast<double>(n);
    rover_learner_destroy(l);
}
BENCHMARK(BM_CApi_LearnerRun1M)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// rover_batch_step of 256 environments with every output asked for
// (observations, abstract states, rewards, terminated, returns), as a
// vectorised RL environment does. Actions from the fixed sequence.
void BM_CApi_BatchStep256(benchmark::State &state) {
    constexpr std::size_t kN = 256;
    const int mode = static_cast<int>(state.range(0));
    rover_batch *b = nullptr;
    if (!check(state, rover_batch_create(&b, fx().model, fx().abstraction, kN, mode), "rover_batch_create")) return;
    std::vector<double> obs(kN * ROVER_OBS_SIZE), rewards(kN), returns(kN);
    std::vector<std::int64_t> abs(kN);
    std::vector<std::uint8_t> term(kN);
    std::vector<std::int32_t> actions(kActionCount + kN);
    for (std::size_t i = 0; i < actions.size(); ++i) {
        int a = kActions.a[i % kActionCount];
        actions[i] = mode == ROVER_BATCH_CHOICE ? (a & 1) : a;
    }
    if (!check(state, rover_batch_reset(b, 1, obs.data(), obs.size(), abs.data(), abs.size()), "rover_batch_reset")) return;
    std::size_t off = 0;
    int bad = 0;
    const std::uint64_t a0 = allocations();
    for (auto _ : state) {
        bad |= rover_batch_step(b, actions.data() + off, kN, obs.data(), abs.data(), rewards.data(), term.data(),
                                returns.data());
        off = (off + 37) & (kActionCount - 1);
        benchmark::ClobberMemory();
    }
    report_allocs(state, a0);
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kN));
    if (bad) state.SkipWithError("a call failed");
    rover_batch_destroy(b);
}
BENCHMARK(BM_CApi_BatchStep256)->Arg(ROVER_BATCH_PRIMITIVE)->Arg(ROVER_BATCH_CHOICE);

}  // namespace

BENCHMARK_MAIN();
