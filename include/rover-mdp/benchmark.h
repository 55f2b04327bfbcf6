/**
 * @file benchmark.h
 * @brief Experimental: the benchmark protocol of docs/benchmark.md, its
 *        reserved evaluation seeds and its evaluation.
 *
 * The benchmark scores a policy of the default model on fixed episodes that
 * no learner trains on: ROVER_BENCHMARK_STREAMS streams of episodes, the
 * seeds ROVER_BENCHMARK_SEED + i for i = 0 .. ROVER_BENCHMARK_STREAMS - 1,
 * each run from its episode 0. These seeds are reserved for evaluation:
 * `rover-mdp learn` refuses a seed whose learning or greedy-evaluation
 * episodes would use one (rover_benchmark_reserved()). A vector environment
 * of ROVER_BENCHMARK_STREAMS sub-environments reset with the seed
 * ROVER_BENCHMARK_SEED runs exactly these episodes, so a policy stepped from
 * outside the library (a neural network in Python) meets the same days.
 *
 * Declared only when ROVER_MDP_EXPERIMENTAL is defined; exported under the
 * version node ROVER_MDP_EXPERIMENTAL, outside the ABI promise.
 */
#ifndef ROVER_MDP_BENCHMARK_H
#define ROVER_MDP_BENCHMARK_H

#include "rover-mdp/common.h"
#include "rover-mdp/evaluate.h"
#include "rover-mdp/model.h"
#include "rover-mdp/policy.h"

#if defined(ROVER_MDP_EXPERIMENTAL)

#ifdef __cplusplus
extern "C" {
#endif

/** The first reserved seed (the bytes of "bench" followed by zeros): far
    from the small seeds people type, so no default or typed seed meets it. */
#define ROVER_BENCHMARK_SEED UINT64_C(0x62656e6368000000)

/** Number of reserved seeds, one stream of episodes each. */
#define ROVER_BENCHMARK_STREAMS 100u

/**
 * @brief The reserved evaluation seeds.
 * @param[out] first Receives ROVER_BENCHMARK_SEED (may be NULL).
 * @param[out] count Receives ROVER_BENCHMARK_STREAMS (may be NULL).
 * @return ROVER_OK.
 */
ROVER_API int rover_benchmark_seeds(uint64_t *first, uint32_t *count);

/**
 * @brief Whether a seed is one of the reserved evaluation seeds.
 * @param seed A seed.
 * @param[out] out Receives 1 if @p seed is in [ROVER_BENCHMARK_SEED,
 *                 ROVER_BENCHMARK_SEED + ROVER_BENCHMARK_STREAMS), else 0.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (NULL).
 */
ROVER_API int rover_benchmark_reserved(uint64_t seed, int *out);

/**
 * @brief Evaluate a policy on the benchmark's episodes.
 *
 * Runs episodes / ROVER_BENCHMARK_STREAMS episodes of each reserved stream:
 * the episodes (ROVER_BENCHMARK_SEED + i, k), for every stream i and k from
 * 0. The returns are ordered stream by stream (@p returns[i * E + k] with E
 * = episodes / ROVER_BENCHMARK_STREAMS) and summarised in that order, so
 * rover_summarize() of the same returns gives the same bits. The result does
 * not depend on @p threads.
 * @param model The model (borrowed for the call).
 * @param policy The policy (borrowed for the call), as rover_evaluate().
 * @param episodes Number of episodes, a positive multiple of
 *                 ROVER_BENCHMARK_STREAMS, at most ROVER_MAX_EPISODES.
 * @param threads Number of threads, 0 (one per core) to ROVER_MAX_THREADS.
 * @param[out] out Receives the statistics. Untouched on failure.
 * @param[out] returns Caller-owned array receiving the returns, or NULL.
 * @param returns_len Length of @p returns, at least @p episodes when given.
 * @return As rover_evaluate(); ROVER_E_INVALID_ARGUMENT also for an episode
 *         count that is not a multiple of ROVER_BENCHMARK_STREAMS.
 */
ROVER_API int rover_benchmark_evaluate(const rover_model *model, const rover_policy *policy, uint64_t episodes,
                                       uint32_t threads, rover_summary *out, double *returns, size_t returns_len);

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_EXPERIMENTAL */

#endif /* ROVER_MDP_BENCHMARK_H */
