// C API: the benchmark protocol (rover-mdp/benchmark.h, experimental tier).
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/benchmark.h"

#include <string>
#include <vector>

#include "capi/capi.hpp"
#include "eval/evaluate.hpp"

using namespace rover;
using namespace rover::capi;

extern "C" {

int rover_benchmark_seeds(uint64_t *first, uint32_t *count) {
    return guard(__func__, [&] {
        if (first) *first = ROVER_BENCHMARK_SEED;
        if (count) *count = ROVER_BENCHMARK_STREAMS;
    });
}

int rover_benchmark_reserved(uint64_t seed, int *out) {
    return guard(__func__, [&] {
        require(out, "out") = seed >= ROVER_BENCHMARK_SEED && seed - ROVER_BENCHMARK_SEED < ROVER_BENCHMARK_STREAMS ? 1 : 0;
    });
}

int rover_benchmark_evaluate(const rover_model *model, const rover_policy *policy, uint64_t episodes, uint32_t threads,
                             rover_summary *out, double *returns, size_t returns_len) {
    return guard(__func__, [&] {
        const rover_model &m = require(model, "model");
        const Policy &p = require(policy, "policy").policy;
        require(out, "out");
        check_episodes(episodes);
        check_threads(threads);
        if (episodes % ROVER_BENCHMARK_STREAMS != 0) {
            fail(ROVER_E_INVALID_ARGUMENT, "episodes = " + std::to_string(episodes) + " is not a multiple of " +
                                               std::to_string(ROVER_BENCHMARK_STREAMS) +
                                               " (ROVER_BENCHMARK_STREAMS: every reserved stream runs as many episodes)");
        }
        if (returns && returns_len < episodes) {
            fail(ROVER_E_INVALID_ARGUMENT, "returns_len = " + std::to_string(returns_len) + " is smaller than episodes = " +
                                               std::to_string(episodes));
        }
        std::vector<double> own;
        if (!returns) {
            own.resize(static_cast<std::size_t>(episodes));
            returns = own.data();
        }
        const std::uint64_t per_stream = episodes / ROVER_BENCHMARK_STREAMS;
        for (std::uint64_t i = 0; i < ROVER_BENCHMARK_STREAMS; ++i) {
            evaluate(m.model, p, per_stream, ROVER_BENCHMARK_SEED + i, threads, returns + i * per_stream);
        }
        // One pass in episode order, as rover_summarize() makes it.
        Moments moments;
        for (std::uint64_t j = 0; j < episodes; ++j) moments.add(returns[j]);
        to_c(summarize(moments), *out);
    });
}

}  // extern "C"
