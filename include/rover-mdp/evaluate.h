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


/**
 * @defgroup rover_options Options structs
 * @brief Versioned argument structs for the calls that grow (ROVER_MDP_1.2).
 *
 * Each struct starts with an `unsigned int version` member. Initialise it
 * with its `..._OPTIONS_INIT` macro or its `..._options_init()` function,
 * then set the members you need: the library reads only the members that
 * the struct's version has, so a program built against these headers keeps
 * working with every later 1.x library, and members added later take their
 * defaults. A version newer than the library knows is refused with
 * ROVER_E_INVALID_ARGUMENT and a message naming both. Passing NULL for an
 * options pointer means every default.
 * @{
 */

/** Version of rover_evaluate_options these headers describe. */
#define ROVER_EVALUATE_OPTIONS_VERSION 1

/** Options of rover_evaluate_ext(). */
typedef struct rover_evaluate_options {
    unsigned int version;  /**< ROVER_EVALUATE_OPTIONS_VERSION. */
    uint64_t seed;         /**< Seed of the episodes' streams (default 0). */
    uint32_t threads;      /**< 0 (default: one per core) to ROVER_MAX_THREADS; the result does not depend on it. */
    double *returns;       /**< Caller-owned array receiving each episode's return in order, or NULL (default). */
    size_t returns_len;    /**< Length of @c returns; at least the episode count when @c returns is set. */
    /** Index of the first episode: the call runs episodes (seed, first_episode + i)
        for i = 0..episodes-1 (default 0). Splitting a range of episodes over
        several calls (or machines) and running them all gives every episode's
        return exactly once, the same as one call would. */
    uint64_t first_episode;
} rover_evaluate_options;

/** Initialiser of rover_evaluate_options: every member at its default. */
#define ROVER_EVALUATE_OPTIONS_INIT {ROVER_EVALUATE_OPTIONS_VERSION, 0, 0, NULL, 0, 0}

/**
 * @brief Initialise evaluation options to their defaults (as
 *        ROVER_EVALUATE_OPTIONS_INIT does, for languages without the macro).
 * @param[out] opts The struct to fill.
 * @param version ROVER_EVALUATE_OPTIONS_VERSION.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (NULL, unknown version).
 */
ROVER_API int rover_evaluate_options_init(rover_evaluate_options *opts, unsigned int version);

/**
 * @brief Evaluate a policy on @p episodes episodes, with options.
 *
 * With default options the result is that of
 * rover_evaluate(model, policy, episodes, 0, 0, out, NULL, 0); with
 * @c seed, @c threads and @c returns set, that of rover_evaluate() with the
 * same arguments, bit for bit.
 * @param model The model (borrowed for the call).
 * @param policy The policy (borrowed for the call); see rover_evaluate().
 * @param episodes Number of episodes, 1..ROVER_MAX_EPISODES.
 * @param opts Options, or NULL for the defaults.
 * @param[out] out Receives the statistics. Untouched on failure.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (also when first_episode +
 *         episodes would pass 2^64); ROVER_E_MISMATCH; ROVER_E_CALLBACK;
 *         ROVER_E_NO_MEMORY.
 */
ROVER_API int rover_evaluate_ext(const rover_model *model, const rover_policy *policy, uint64_t episodes,
                                 const rover_evaluate_options *opts, rover_summary *out);

/** @} */

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_EVALUATE_H */
