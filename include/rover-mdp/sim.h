/**
 * @file sim.h
 * @brief The simulator: one rover day at a time, primitive actions and the
 *        investigate macro-action.
 *
 * A simulator owns its random stream. Episode @c e of seed @c s always
 * produces the same random numbers, on every platform, whatever else runs;
 * see docs/model.md for the generator and how draws are made.
 *
 * Thread safety: a simulator must be used by one thread at a time. Use one
 * simulator per thread; they may share a model.
 */
#ifndef ROVER_MDP_SIM_H
#define ROVER_MDP_SIM_H

#include "rover-mdp/common.h"
#include "rover-mdp/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Primitive actions of the full MDP. */
typedef enum rover_action {
    ROVER_ACTION_LEAVE = 0,        /**< Leave the current site and traverse to a new one. */
    ROVER_ACTION_PICTURE = 1,      /**< Take a picture of the current site. */
    ROVER_ACTION_SPECTROMETER = 2, /**< Run the spectrometer at the current site. */
    ROVER_ACTION_WAIT = 3          /**< Wait (the battery may recharge). */
} rover_action;

/** Number of primitive actions. */
#define ROVER_ACTION_COUNT 4

/** Choices of the restricted two-action view, made on arrival at a site. */
typedef enum rover_choice {
    ROVER_CHOICE_LEAVE = 0,       /**< Leave the site at once. */
    ROVER_CHOICE_INVESTIGATE = 1  /**< Run the investigate macro-action, then leave. */
} rover_choice;

/** Number of choices of the two-action view. */
#define ROVER_CHOICE_COUNT 2

/** Site difficulty values (the "difficulty" observation). */
typedef enum rover_difficulty {
    ROVER_DIFFICULTY_EASY = 0,   /**< Easy site. */
    ROVER_DIFFICULTY_MEDIUM = 1, /**< Medium site. */
    ROVER_DIFFICULTY_HARD = 2    /**< Hard site. */
} rover_difficulty;

/**
 * @name Observation layout
 * rover_sim_observe() writes ROVER_OBS_SIZE doubles in this order.
 * @{
 */
#define ROVER_OBS_TIME 0          /**< Time remaining in the day, hours, [0, day_length]. */
#define ROVER_OBS_BATTERY 1       /**< Battery charge, Ah, [0, battery_capacity]. */
#define ROVER_OBS_STORAGE 2       /**< Free data storage, units of 1 M, integer. */
#define ROVER_OBS_DIFFICULTY 3    /**< Difficulty of the current site, a rover_difficulty. */
#define ROVER_OBS_IMPORTANCE 4    /**< Importance of the current site, integer 0..9. */
#define ROVER_OBS_PICTURES 5      /**< Pictures taken at the current site, 0..2. */
#define ROVER_OBS_SPECTROMETER 6  /**< 1 if satisfactory spectrometer data were obtained here, else 0. */
#define ROVER_OBS_SIZE 7          /**< Number of observation values. */
/** @} */

/** Opaque simulator handle. */
typedef struct rover_sim rover_sim;

/**
 * @brief Create a simulator positioned at the start of episode 0 of @p seed.
 * @param[out] out Receives the new handle, owned by the caller (release it
 *                 with rover_sim_destroy()). Untouched on failure.
 * @param model The model; its parameters are copied, the handle is borrowed
 *              only for the duration of the call.
 * @param seed Seed of the random stream.
 * @return ROVER_OK, ROVER_E_INVALID_ARGUMENT or ROVER_E_NO_MEMORY.
 */
ROVER_API int rover_sim_create(rover_sim **out, const rover_model *model, uint64_t seed);

/**
 * @brief Release a simulator.
 * @param sim The handle, or NULL (then nothing happens).
 */
ROVER_API void rover_sim_destroy(rover_sim *sim);

/**
 * @brief Start episode @p episode of seed @p seed from the start state s0.
 *
 * The random draws of an episode depend only on (seed, episode), so this
 * reproduces any episode of an evaluation run.
 * @param sim The simulator.
 * @param seed Seed of the random stream.
 * @param episode Episode index within the seed.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_sim_reset(rover_sim *sim, uint64_t seed, uint64_t episode);

/**
 * @brief Start the next episode of the current seed (episode index + 1).
 * @param sim The simulator.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_sim_reset_next(rover_sim *sim);

/**
 * @brief Apply one primitive action.
 *
 * See docs/model.md for each action's effect; an action that the rover's
 * resources do not allow is carried out as a wait.
 * @param sim The simulator.
 * @param action A rover_action.
 * @param[out] reward Receives the reward of this step (may be NULL).
 * @param[out] done Receives 1 if the day is over after this step, else 0 (may be NULL).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT for an unknown action;
 *         ROVER_E_STATE if the episode is already over (nothing changes).
 */
ROVER_API int rover_sim_step(rover_sim *sim, int action, double *reward, int *done);

/**
 * @brief Run the investigate macro-action at the current site.
 *
 * Takes pictures until two have been taken, then runs the spectrometer until
 * the data are satisfactory, waiting for the battery when it is too low; it
 * stops early when storage runs out for pictures, after the spectrometer run
 * limit, or when the day ends. The rover stays at the site.
 * @param sim The simulator.
 * @param[out] reward Receives the reward collected during the macro (non-zero
 *                    only if the day ends at this site; may be NULL).
 * @param[out] done Receives 1 if the day is over, else 0 (may be NULL).
 * @param[out] steps Receives the number of primitive steps taken (may be NULL).
 * @return ROVER_OK; ROVER_E_STATE if the episode is already over.
 */
ROVER_API int rover_sim_investigate(rover_sim *sim, double *reward, int *done, uint32_t *steps);

/**
 * @brief Take one decision of the restricted two-action view.
 *
 * ROVER_CHOICE_INVESTIGATE runs the investigate macro and then leaves;
 * ROVER_CHOICE_LEAVE leaves at once. Either way the call returns at the next
 * site (or at the end of the day).
 * @param sim The simulator.
 * @param choice A rover_choice.
 * @param[out] reward Receives the reward of the decision (may be NULL).
 * @param[out] done Receives 1 if the day is over, else 0 (may be NULL).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT for an unknown choice;
 *         ROVER_E_STATE if the episode is already over.
 */
ROVER_API int rover_sim_decide(rover_sim *sim, int choice, double *reward, int *done);

/**
 * @brief Read the full state.
 * @param sim The simulator.
 * @param[out] out Caller-owned array receiving the values in the
 *                 ROVER_OBS_* order.
 * @param len Length of @p out; must be at least ROVER_OBS_SIZE.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (then @p out is untouched).
 */
ROVER_API int rover_sim_observe(const rover_sim *sim, double *out, size_t len);

/**
 * @brief Apply one primitive action and read the state it leads to, in one
 *        call: rover_sim_step() followed by rover_sim_observe().
 *
 * For callers that pay for every call into the library (bindings through an
 * FFI): an environment step then costs one crossing instead of two. The
 * reward, the done flag and the observation are bit for bit those of the two
 * separate calls.
 *
 * Every argument is checked before the simulator moves: a failing call (an
 * unknown action, a short or missing @p obs, a finished episode) changes
 * neither the simulator nor any output.
 * @param sim The simulator.
 * @param action A rover_action.
 * @param[out] reward Receives the reward of this step (may be NULL).
 * @param[out] done Receives 1 if the day is over after this step, else 0 (may be NULL).
 * @param[out] obs Caller-owned array receiving the state after the step in
 *                 the ROVER_OBS_* order, or NULL (with @p obs_len 0) to skip
 *                 the observation, which makes the call rover_sim_step().
 * @param obs_len Length of @p obs: at least ROVER_OBS_SIZE, or 0 when @p obs
 *                is NULL.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT for an unknown action, an
 *         @p obs_len smaller than ROVER_OBS_SIZE with a non-NULL @p obs, or a
 *         NULL @p obs with a non-zero @p obs_len; ROVER_E_STATE if the
 *         episode is already over. Nothing changes on failure.
 */
ROVER_API int rover_sim_step_observe(rover_sim *sim, int action, double *reward, int *done, double *obs,
                                     size_t obs_len);

/**
 * @brief Whether the day is over.
 * @param sim The simulator.
 * @param[out] out Receives 1 if the episode has ended, else 0.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_sim_is_done(const rover_sim *sim, int *out);

/**
 * @brief Total reward collected so far in the current episode.
 * @param sim The simulator.
 * @param[out] out Receives the undiscounted sum of rewards.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_sim_total_reward(const rover_sim *sim, double *out);

/**
 * @brief Number of primitive steps taken so far in the current episode.
 * @param sim The simulator.
 * @param[out] out Receives the count.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_sim_step_count(const rover_sim *sim, uint64_t *out);

/**
 * @name Copyable state (since 1.2)
 * A planner (rollouts, Monte Carlo tree search) branches from a state many
 * times: rover_sim_clone() gives an independent simulator that continues
 * exactly as the original would, and rover_sim_save_state() /
 * rover_sim_restore_state() put the whole simulator (state, episode
 * bookkeeping and the random stream's position) into a fixed-size value the
 * caller owns, copies by assignment and keeps as long as it likes.
 * @{
 */

/** Number of 64-bit words of a rover_sim_state. */
#define ROVER_SIM_STATE_WORDS 16

/**
 * @brief A saved simulator, as written by rover_sim_save_state().
 *
 * Opaque: the layout of @c words is private to the library and may change
 * between releases; the size of the struct never changes within ABI 1. The
 * value holds a format version, the fingerprint of the model it was taken
 * under and a checksum: rover_sim_restore_state() refuses a value from
 * another model, another format version, or one that was altered. It holds
 * no pointer, so it may be copied with memcpy or assignment, kept after the
 * simulator is destroyed, and restored into any simulator of an equal model
 * (in this process; it is not a file format).
 */
typedef struct rover_sim_state {
    uint64_t words[ROVER_SIM_STATE_WORDS]; /**< Private to the library. */
} rover_sim_state;

/**
 * @brief Create an independent copy of a simulator.
 * The copy has the same model, state, episode, step count, total reward and
 * random stream position: given the same actions, it produces bit for bit the
 * same rewards and observations as the original. The two share nothing that
 * either one modifies, so they may be used by two threads at once.
 * @param[out] out Receives the new handle, owned by the caller (release it
 *                 with rover_sim_destroy()). Untouched on failure.
 * @param sim The simulator to copy (not modified).
 * @return ROVER_OK, ROVER_E_INVALID_ARGUMENT or ROVER_E_NO_MEMORY.
 */
ROVER_API int rover_sim_clone(rover_sim **out, const rover_sim *sim);

/**
 * @brief Save the whole simulator into a caller-owned value.
 * Restoring it later (rover_sim_restore_state()) puts a simulator of the same
 * model back exactly here, random stream included.
 * @param sim The simulator (not modified).
 * @param[out] out Receives the saved state. Untouched on failure.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_sim_save_state(const rover_sim *sim, rover_sim_state *out);

/**
 * @brief Put a simulator back into a state saved by rover_sim_save_state().
 * @param sim The simulator; its model must have the fingerprint of the model
 *            the state was saved under (its seed and episode need not match:
 *            they are restored too).
 * @param state The saved state.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT for a NULL argument or a value
 *         that is not a saved state of this format version (wrong tag,
 *         version or checksum, or fields outside the model's ranges);
 *         ROVER_E_MISMATCH for a state saved under another model. Nothing
 *         changes on failure.
 */
ROVER_API int rover_sim_restore_state(rover_sim *sim, const rover_sim_state *state);

/**
 * @brief Give a simulator a fresh random stream without changing its state.
 * The state, step count and total reward stay; the random stream moves to
 * the start of episode @p episode of @p seed, which then count as the
 * current seed and episode (rover_sim_reset_next() continues from them).
 * A restored state replays the future it was saved with, random draws
 * included; a planner that wants to sample other futures from the same state
 * (Monte Carlo rollouts, tree search) restores it and then reseeds, with a
 * different (seed, episode) per rollout.
 * @param sim The simulator.
 * @param seed Seed of the new random stream.
 * @param episode Episode index of the new random stream within @p seed.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_sim_reseed(rover_sim *sim, uint64_t seed, uint64_t episode);

/** @} */

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_SIM_H */
