/**
 * @file batch.h
 * @brief Step many simulators with one call, for vectorised RL environments.
 *
 * A batch of N simulators takes N actions from and writes N results into
 * caller-owned arrays, so that a scripting language pays its per-call
 * overhead once per batch instead of once per environment. Environment i of
 * a batch reset with seed s runs episodes (s + i, 0), (s + i, 1), ...
 * Finished episodes restart automatically in the Gymnasium "next step" style:
 * the step after the one that reported terminated resets that environment,
 * ignores its action and reports reward 0.
 *
 * Thread safety: a batch must be used by one thread at a time.
 */
#ifndef ROVER_MDP_BATCH_H
#define ROVER_MDP_BATCH_H

#include "rover-mdp/common.h"
#include "rover-mdp/model.h"
#include "rover-mdp/policy.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest number of environments in one batch. */
#define ROVER_MAX_BATCH 1048576u

/** What the actions of a batch mean. */
typedef enum rover_batch_mode {
    ROVER_BATCH_PRIMITIVE = 0, /**< Actions are rover_action values. */
    ROVER_BATCH_CHOICE = 1     /**< Actions are rover_choice values (investigate then leave, or leave). */
} rover_batch_mode;

/** Opaque batch handle. */
typedef struct rover_batch rover_batch;

/**
 * @brief Create a batch of @p n simulators; call rover_batch_reset() before stepping.
 * @param[out] out Receives the handle, owned by the caller (release it with
 *                 rover_batch_destroy()). Untouched on failure.
 * @param model The model (its parameters are copied).
 * @param abstraction An abstraction for abstract-state outputs, or NULL (copied).
 * @param n Number of environments, 1..ROVER_MAX_BATCH.
 * @param mode A rover_batch_mode.
 * @return ROVER_OK, ROVER_E_INVALID_ARGUMENT, ROVER_E_MISMATCH (abstraction
 *         made for a model with other ranges), ROVER_E_LIMIT or
 *         ROVER_E_NO_MEMORY.
 */
ROVER_API int rover_batch_create(rover_batch **out, const rover_model *model,
                                 const rover_abstraction *abstraction, size_t n, int mode);

/**
 * @brief Release a batch.
 * @param batch The handle, or NULL (then nothing happens).
 */
ROVER_API void rover_batch_destroy(rover_batch *batch);

/**
 * @brief Number of environments.
 * @param batch The batch.
 * @param[out] out Receives N.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_batch_size(const rover_batch *batch, size_t *out);

/**
 * @brief Reset every environment: environment i starts episode (seed + i, 0).
 * @param batch The batch.
 * @param seed Base seed.
 * @param[out] obs Caller-owned array of N * ROVER_OBS_SIZE doubles receiving
 *                 the observations (environment-major), or NULL.
 * @param obs_len Its length.
 * @param[out] abstract_states Caller-owned array of N receiving the abstract
 *                 states (needs an abstraction), or NULL.
 * @param abstract_len Its length.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (short array; abstract states
 *         asked of a batch without abstraction).
 */
ROVER_API int rover_batch_reset(rover_batch *batch, uint64_t seed, double *obs, size_t obs_len,
                                int64_t *abstract_states, size_t abstract_len);

/**
 * @brief Step every environment once.
 *
 * All arrays are caller-owned and environment-major; every output may be
 * NULL when not wanted. Every action is checked before any environment
 * moves, so an invalid action changes nothing.
 * @param batch The batch (reset at least once).
 * @param actions N actions (rover_action or rover_choice per the mode).
 * @param n N.
 * @param[out] obs N * ROVER_OBS_SIZE doubles, or NULL.
 * @param[out] abstract_states N abstract states, or NULL.
 * @param[out] rewards N rewards, or NULL.
 * @param[out] terminated N flags, 1 where the day ended on this step, or NULL.
 * @param[out] episode_returns N values: the episode's total reward so far
 *                 (its final return where terminated is 1), or NULL.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (wrong n, invalid action, no
 *         abstraction for abstract states); ROVER_E_STATE (never reset).
 */
ROVER_API int rover_batch_step(rover_batch *batch, const int32_t *actions, size_t n, double *obs,
                               int64_t *abstract_states, double *rewards, uint8_t *terminated,
                               double *episode_returns);

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_BATCH_H */
