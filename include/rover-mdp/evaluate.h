/**
 * @file evaluate.h
 * @brief Monte Carlo evaluation of a policy over many episodes, in parallel.
 *
 * Episode i of an evaluation with seed s is episode (s, i) of the simulator,
 * so results are bit-identical for every thread count.
 */
#ifndef ROVER_MDP_EVALUATE_H
#define ROVER_MDP_EVALUATE_H

#include "rover-mdp/common.h"
#include "rover-mdp/model.h"
#include "rover-mdp/policy.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest number of episodes one evaluation call accepts. */
#define ROVER_MAX_EPISODES 10000000000ULL

/** Largest number of threads one call accepts (0 means one per core). */
#define ROVER_MAX_THREADS 256u

/** Statistics of the returns of a set of episodes. The layout is frozen within an ABI major. */
typedef struct rover_summary {
    uint64_t episodes; /**< Number of episodes. */
    double mean;       /**< Mean total reward. */
    double sd;         /**< Sample standard deviation (n - 1 in the denominator; 0 when n = 1). */
    double se;         /**< Standard error of the mean, sd / sqrt(n). */
    double min;        /**< Smallest return. */
    double max;        /**< Largest return. */
} rover_summary;

/**
 * @brief Evaluate a policy on @p episodes episodes from @p seed.
 *
 * @param model The model (borrowed for the call).
 * @param policy The policy (borrowed for the call). A tabular or callback
 *               policy's abstraction must have been made for a model with
 *               the same ranges (day length, battery capacity, storage).
 * @param episodes Number of episodes, 1..ROVER_MAX_EPISODES.
 * @param seed Seed; episode i uses the stream (seed, i).
 * @param threads Number of threads, 0 (one per core) to ROVER_MAX_THREADS.
 *                The result does not depend on it.
 * @param[out] out Receives the statistics. Untouched on failure.
 * @param[out] returns Caller-owned array receiving each episode's return in
 *                     episode order, or NULL.
 * @param returns_len Length of @p returns; when @p returns is not NULL it
 *                    must be at least @p episodes.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT; ROVER_E_MISMATCH (abstraction
 *         made for other ranges); ROVER_E_CALLBACK (a callback policy
 *         failed); ROVER_E_NO_MEMORY.
 */
ROVER_API int rover_evaluate(const rover_model *model, const rover_policy *policy, uint64_t episodes,
                             uint64_t seed, uint32_t threads, rover_summary *out, double *returns,
                             size_t returns_len);

/**
 * @brief Statistics of an array of returns (the same as rover_evaluate() computes).
 * @param values The values.
 * @param n Their number, at least 1.
 * @param[out] out Receives the statistics.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (NULL, n = 0, a non-finite value).
 */
ROVER_API int rover_summarize(const double *values, size_t n, rover_summary *out);

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_EVALUATE_H */
