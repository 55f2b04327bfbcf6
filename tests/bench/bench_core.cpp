// Benchmarks of the C++ core (linked from the rover_core objects, with the
// header-only simulator inlined here as it is in the library's loops).
//
// Every benchmark reports allocs/iter: operator new calls inside the timed
// loop per iteration (the hot paths must show 0).
#include <benchmark/benchmark.h>

#include <cstdint>

#include "alloc_counter.hpp"
#include "eval/evaluate.hpp"
#include "learn/learner.hpp"
#include "policy/abstraction.hpp"
#include "policy/policy.hpp"
#include "sim/simulator.hpp"

using namespace rover;
using rover_bench::allocations;
using rover_bench::kActionCount;
using rover_bench::kActions;

namespace {

const ModelPtr &default_model() {
    static const ModelPtr m = make_model(Params());
    return m;
}

void report_allocs(benchmark::State &state, std::uint64_t before) {
    state.counters["allocs/iter"] =
        benchmark::Counter(static_cast<double>(allocations() - before), benchmark::Counter::kAvgIterations);
}

// One primitive step (the fixed random action sequence); when the day ends
// the next episode is started inside the timed loop, so the figure includes
// the reset amortised over the episode (see BM_Core_Reset for its cost and
// the episodes/step counter for how often it happens).
void BM_Core_Step(benchmark::State &state) {
    Simulator sim(default_model(), 1);
    std::uint64_t episode = 0, resets = 0, i = 0;
    double sum = 0.0;
    const std::uint64_t a0 = allocations();
    for (auto _ : state) {
        sum += sim.step(static_cast<Action>(kActions.a[i++ & (kActionCount - 1)]));
        if (sim.done()) {
            sim.reset(1, ++episode);
            ++resets;
        }
    }
    benchmark::DoNotOptimize(sum);
    report_allocs(state, a0);
    state.counters["episodes/step"] = benchmark::Counter(static_cast<double>(resets), benchmark::Counter::kAvgIterations);
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Core_Step);

void BM_Core_Reset(benchmark::State &state) {
    Simulator sim(default_model(), 1);
    std::uint64_t episode = 0;
    const std::uint64_t a0 = allocations();
    for (auto _ : state) {
        sim.reset(1, ++episode);
        benchmark::DoNotOptimize(sim.state());
    }
    report_allocs(state, a0);
}
BENCHMARK(BM_Core_Reset);

// One episode of the threshold policy (threshold 3, default model), as the
// evaluation engine runs it: rover::run_episode.
void BM_Core_ThresholdEpisode(benchmark::State &state) {
    Simulator sim(default_model(), 1);
    const ThresholdPolicy policy{static_cast<int>(state.range(0))};
    std::uint64_t e = 0, steps = 0;
    double sum = 0.0;
    const std::uint64_t a0 = allocations();
    for (auto _ : state) {
        sum += run_episode(sim, policy, 1, e++);
        steps += sim.steps();
    }
    benchmark::DoNotOptimize(sum);
    report_allocs(state, a0);
    state.counters["steps/episode"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Core_ThresholdEpisode)->Arg(3);

// The investigate macro at a fresh site, followed by the leave that takes
// the rover to the next one (a decide(investigate) without the policy).
// BM_Core_Leave is the leave alone: the difference is the macro's cost.
void BM_Core_Investigate(benchmark::State &state) {
    Simulator sim(default_model(), 1);
    std::uint64_t episode = 0;
    std::uint64_t steps = 0;
    double sum = 0.0;
    const std::uint64_t a0 = allocations();
    for (auto _ : state) {
        std::uint32_t n = 0;
        sum += sim.investigate(&n);
        steps += n;
        if (!sim.done()) sum += sim.leave();
        if (sim.done()) sim.reset(1, ++episode);
    }
    benchmark::DoNotOptimize(sum);
    report_allocs(state, a0);
    state.counters["macro_steps/iter"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_Core_Investigate);

void BM_Core_Leave(benchmark::State &state) {
    Simulator sim(default_model(), 1);
    std::uint64_t episode = 0;
    double sum = 0.0;
    const std::uint64_t a0 = allocations();
    for (auto _ : state) {
        sum += sim.leave();
        if (sim.done()) sim.reset(1, ++episode);
    }
    benchmark::DoNotOptimize(sum);
    report_allocs(state, a0);
}
BENCHMARK(BM_Core_Leave);

// The learner's episode and update: Learner::learn_episode with the
// paper's abstraction (6 time bins x 10 importance values).
void BM_Core_LearnEpisode(benchmark::State &state) {
    const ModelPtr &m = default_model();
    Learner learner(m, Abstraction(*m, 6, 1, 1, 1), 1);
    double sum = 0.0;
    const std::uint64_t a0 = allocations();
    for (auto _ : state) sum += learner.learn_episode();
    benchmark::DoNotOptimize(sum);
    report_allocs(state, a0);
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Core_LearnEpisode);

// One learning episode of an algorithm (argument 0: rover_learner_algorithm)
// over an action set (argument 1: 0 macro, 1 primitive), paper settings and
// abstraction: the learners' cost per episode side by side (docs/learners.md,
// "Cost per episode"). Reports visits/episode, the visit counts' growth per
// episode (every decision for q and sarsa, the first visits for mc).
void BM_Core_LearnEpisodeAlgo(benchmark::State &state) {
    const ModelPtr &m = default_model();
    const auto algorithm = static_cast<Algorithm>(state.range(0));
    const auto actions = static_cast<ActionSet>(state.range(1));
    Learner learner(m, Abstraction(*m, 6, 1, 1, 1), 1, algorithm, actions);
    for (int i = 0; i < 1000; ++i) learner.learn_episode();  // past the first episodes' short traces
    const std::uint64_t visits0 = learner.visits.sum();
    double sum = 0.0;
    const std::uint64_t a0 = allocations();
    for (auto _ : state) sum += learner.learn_episode();
    benchmark::DoNotOptimize(sum);
    report_allocs(state, a0);
    state.counters["visits/episode"] = benchmark::Counter(
        static_cast<double>(learner.visits.sum() - visits0), benchmark::Counter::kAvgIterations);
    state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Core_LearnEpisodeAlgo)
    ->ArgNames({"algorithm", "actions"})
    ->Args({0, 0})
    ->Args({3, 0})
    ->Args({0, 1})
    ->Args({2, 1})
    ->Args({3, 1});

// The evaluation engine itself (no C API), 1,000,000 threshold-3 episodes.
void BM_Core_Evaluate1M(benchmark::State &state) {
    const Policy policy = ThresholdPolicy{3};
    const unsigned threads = static_cast<unsigned>(state.range(0));
    Summary s{};
    for (auto _ : state) {
        s = evaluate(default_model(), policy, 1000000, 1, threads, nullptr);
        benchmark::DoNotOptimize(s);
    }
    state.counters["mean"] = s.mean;
    state.counters["threads"] = threads;
}
BENCHMARK(BM_Core_Evaluate1M)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
