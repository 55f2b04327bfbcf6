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


/** When a finished episode restarts (rover_batch_options::autoreset). */
typedef enum rover_autoreset {
    /** The step after the one that reported terminated resets that
        environment, ignores its action and reports reward 0 (Gymnasium's
        NEXT_STEP; the behaviour of rover_batch_create()). */
    ROVER_AUTORESET_NEXT_STEP = 0,
    /** The step that ends an episode also starts the next one: its reward,
        terminated flag and episode return are those of the ending episode,
        its observation and abstract state those of the new episode's start;
        the ending observation goes to the step's @c final_obs (Gymnasium's
        SAME_STEP). */
    ROVER_AUTORESET_SAME_STEP = 1
} rover_autoreset;

/** Version of rover_batch_options these headers describe. */
#define ROVER_BATCH_OPTIONS_VERSION 1

/** Options of rover_batch_create_ext() (see @ref rover_options). */
typedef struct rover_batch_options {
    unsigned int version;                  /**< ROVER_BATCH_OPTIONS_VERSION. */
    int mode;                              /**< A rover_batch_mode (default ROVER_BATCH_PRIMITIVE). */
    const rover_abstraction *abstraction;  /**< For abstract-state outputs (copied), or NULL (default). */
    int autoreset;                         /**< A rover_autoreset (default ROVER_AUTORESET_NEXT_STEP). */
} rover_batch_options;

/** Initialiser of rover_batch_options: every member at its default. */
#define ROVER_BATCH_OPTIONS_INIT {ROVER_BATCH_OPTIONS_VERSION, ROVER_BATCH_PRIMITIVE, NULL, ROVER_AUTORESET_NEXT_STEP}

/**
 * @brief Initialise batch options to their defaults.
 * @param[out] opts The struct to fill.
 * @param version ROVER_BATCH_OPTIONS_VERSION.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (NULL, unknown version).
 */
ROVER_API int rover_batch_options_init(rover_batch_options *opts, unsigned int version);

/**
 * @brief Create a batch of @p n simulators from options; call
 *        rover_batch_reset() before stepping.
 * @param[out] out Receives the handle, owned by the caller (release it with
 *                 rover_batch_destroy()). Untouched on failure.
 * @param model The model (its parameters are copied).
 * @param n Number of environments, 1..ROVER_MAX_BATCH.
 * @param opts Options, or NULL for the defaults.
 * @return As rover_batch_create(); ROVER_E_INVALID_ARGUMENT also for an
 *         unknown autoreset mode.
 */
ROVER_API int rover_batch_create_ext(rover_batch **out, const rover_model *model, size_t n,
                                     const rover_batch_options *opts);

/** Version of rover_batch_step_args these headers describe. */
#define ROVER_BATCH_STEP_ARGS_VERSION 1

/**
 * @brief The arrays of one rover_batch_step_ext() call.
 *
 * Every array is caller-owned and environment-major with N rows (N *
 * ROVER_OBS_SIZE doubles for observations); every output may be NULL when
 * not wanted. Set @c version with ROVER_BATCH_STEP_ARGS_INIT; outputs added
 * in later versions are then NULL, that is, not written.
 */
typedef struct rover_batch_step_args {
    unsigned int version;        /**< ROVER_BATCH_STEP_ARGS_VERSION. */
    const int32_t *actions;      /**< In: N actions (rover_action or rover_choice per the mode). */
    size_t n;                    /**< In: N, the batch size. */
    double *obs;                 /**< Out: observations after the step. */
    int64_t *abstract_states;    /**< Out: abstract states after the step (needs an abstraction). */
    double *rewards;             /**< Out: rewards of the step. */
    uint8_t *terminated;         /**< Out: 1 where the day ended on this step. */
    double *episode_returns;     /**< Out: the episode's total reward so far (the final return where terminated is 1). */
    /** Out: where terminated[i] is 1, row i receives the observation at the
        end of the day (rows of other environments are left untouched). In
        the NEXT_STEP mode it equals that step's @c obs row. */
    double *final_obs;
} rover_batch_step_args;

/** Initialiser of rover_batch_step_args: no arrays. */
#define ROVER_BATCH_STEP_ARGS_INIT {ROVER_BATCH_STEP_ARGS_VERSION, NULL, 0, NULL, NULL, NULL, NULL, NULL, NULL}

/**
 * @brief Step every environment once, with the arrays in a struct.
 *
 * In the NEXT_STEP mode the outputs equal those of rover_batch_step() with
 * the same arrays. Every action is checked before any environment moves.
 * @param batch The batch (reset at least once).
 * @param args The arrays.
 * @return As rover_batch_step(); ROVER_E_INVALID_ARGUMENT also for an
 *         unknown args version.
 */
ROVER_API int rover_batch_step_ext(rover_batch *batch, const rover_batch_step_args *args);

#if defined(ROVER_MDP_EXPERIMENTAL)

/**
 * @brief Experimental: end episodes from outside the model (a time limit).
 *
 * Every environment i with @p mask[i] != 0 restarts as if its last step had
 * reported terminated: the next rover_batch_step() resets it to the next
 * episode of its stream, ignores its action and reports reward 0 (the
 * NEXT_STEP autoreset of a truncated episode, as Gymnasium's vector
 * environments run a time limit). An environment already due to restart
 * stays due. Nothing else changes.
 *
 * Experimental: may change or disappear in any release.
 * @param batch The batch (reset at least once), in the NEXT_STEP mode.
 * @param mask N flags, one per environment.
 * @param n N, the batch size.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (NULL, n not the batch size);
 *         ROVER_E_STATE (never reset, or a SAME_STEP batch, whose episodes
 *         restart within the step that ends them).
 */
ROVER_API int rover_batch_truncate(rover_batch *batch, const uint8_t *mask, size_t n);

#endif /* ROVER_MDP_EXPERIMENTAL */

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_BATCH_H */
