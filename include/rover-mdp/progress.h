/**
 * @file progress.h
 * @brief Experimental: long calls that report their progress.
 *
 * rover_evaluate_progress() is rover_evaluate_ext() with a report after each
 * block of episodes, so that a program can show how far an evaluation has
 * come and stop it (the rover-mdp command's progress line uses it).
 *
 * Declared only when ROVER_MDP_EXPERIMENTAL is defined; exported under the
 * version node ROVER_MDP_EXPERIMENTAL, outside the ABI promise.
 */
#ifndef ROVER_MDP_PROGRESS_H
#define ROVER_MDP_PROGRESS_H

#include "rover-mdp/common.h"
#include "rover-mdp/evaluate.h"

#ifdef __cplusplus
extern "C" {
#endif

#if defined(ROVER_MDP_EXPERIMENTAL)

/**
 * @brief Progress callback of rover_evaluate_progress().
 * Experimental: may change or disappear in any release.
 * @param episodes_done Episodes evaluated so far, a block at a time.
 * @param episodes_total The call's episode count.
 * @param user_data The pointer given to rover_evaluate_progress().
 * @return 0 to go on; any other value stops the evaluation.
 */
typedef int (*rover_evaluate_progress_fn)(uint64_t episodes_done, uint64_t episodes_total, void *user_data);

/**
 * @brief rover_evaluate_ext() with a progress report; the result is the
 *        same, bit for bit. Experimental: may change or disappear in any
 *        release.
 * The callback is called after each block of episodes (blocks fixed by the
 * episode count, at most 4096 of them), one call at a time, from whichever
 * of the evaluation's threads finished the block; @p episodes_done grows
 * with each call and reaches @p episodes in the last.
 * @param model The model (borrowed for the call).
 * @param policy The policy (borrowed for the call); see rover_evaluate().
 * @param episodes Number of episodes, 1..ROVER_MAX_EPISODES.
 * @param opts Options, or NULL for the defaults.
 * @param progress The callback, or NULL (then this is rover_evaluate_ext()).
 * @param user_data Passed to every call of @p progress.
 * @param[out] out Receives the statistics. Untouched on failure.
 * @return As rover_evaluate_ext(), and ROVER_E_CANCELLED when the callback
 *         asked to stop (@p out untouched).
 */
ROVER_API int rover_evaluate_progress(const rover_model *model, const rover_policy *policy, uint64_t episodes,
                                      const rover_evaluate_options *opts, rover_evaluate_progress_fn progress,
                                      void *user_data, rover_summary *out);

#endif /* ROVER_MDP_EXPERIMENTAL */

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_PROGRESS_H */
