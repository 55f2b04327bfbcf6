/**
 * @file variants.h
 * @brief Experimental: the model variants of docs/model.md ("Variants"):
 *        several candidate next sites, and a difficulty the rover cannot see.
 *
 * The variants are switched on by model parameters (@c candidate_sites,
 * @c candidate_importance_correlation, @c hidden_difficulty,
 * @c difficulty_indication_accuracy), so every stable call already runs
 * them: a leave drives to the default candidate (the most important, the
 * lowest index among equals) and the observation's difficulty entry holds
 * the arrival indication when the difficulty is hidden. The calls below
 * give what the stable interface cannot: the choice of the candidate, and
 * the rover's belief about the difficulty.
 *
 * Declared only when ROVER_MDP_EXPERIMENTAL is defined; exported under the
 * version node ROVER_MDP_EXPERIMENTAL, outside the ABI promise.
 */
#ifndef ROVER_MDP_VARIANTS_H
#define ROVER_MDP_VARIANTS_H

#include "rover-mdp/common.h"
#include "rover-mdp/model.h"
#include "rover-mdp/policy.h"
#include "rover-mdp/sim.h"

#if defined(ROVER_MDP_EXPERIMENTAL)

#ifdef __cplusplus
extern "C" {
#endif

/** Largest value of the model parameter @c candidate_sites. */
#define ROVER_MAX_CANDIDATES 8

/**
 * @name Candidate layout
 * rover_sim_candidates() writes ROVER_CANDIDATE_SIZE doubles per candidate,
 * candidate after candidate, in this order.
 * @{
 */
#define ROVER_CANDIDATE_IMPORTANCE 0     /**< Importance of the candidate, integer 0..9. */
#define ROVER_CANDIDATE_DIFFICULTY 1     /**< Its difficulty (a rover_difficulty), or -1 when hidden_difficulty is 1. */
#define ROVER_CANDIDATE_TRAVERSE_TIME 2  /**< Hours the drive to it takes. */
#define ROVER_CANDIDATE_SIZE 3           /**< Number of values per candidate. */
/** @} */

/** Number of values rover_sim_belief() writes: one per difficulty. */
#define ROVER_BELIEF_SIZE 3

/**
 * @brief Start a leave and draw the candidate next sites.
 *
 * If the battery can pay for the drive, draws the model's candidate_sites
 * candidates (docs/model.md, "Candidate sites") without moving the clock or
 * paying any reward, and leaves the rover choosing: read them with
 * rover_sim_candidates(), drive with rover_sim_leave_to(). Otherwise takes
 * the wait that rover_sim_step(ROVER_ACTION_LEAVE) would take (one step) and
 * the rover is not choosing.
 * @param sim The simulator.
 * @param[out] departed Receives 1 if the candidates were drawn, 0 if the
 *                      rover waited instead (may be NULL).
 * @param[out] reward Receives the reward of the wait, if one was taken (the
 *                    site's value when the day ends during it), else 0 (may
 *                    be NULL).
 * @param[out] done Receives 1 if the day is over, else 0 (may be NULL).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT for a model with
 *         candidate_sites = 1 (a leave has nothing to choose:
 *         rover_sim_step(ROVER_ACTION_LEAVE) drives to the only candidate);
 *         ROVER_E_STATE if the episode is over or the rover is already
 *         choosing. Nothing changes on failure.
 */
ROVER_API int rover_sim_depart(rover_sim *sim, int *departed, double *reward, int *done);

/**
 * @brief Whether the rover is choosing among candidates (after
 *        rover_sim_depart(), before rover_sim_leave_to()).
 * @param sim The simulator.
 * @param[out] out Receives 1 if it is choosing, else 0.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_sim_choosing(const rover_sim *sim, int *out);

/**
 * @brief Read the candidates the rover is choosing among.
 * @param sim The simulator; it must be choosing.
 * @param[out] out Caller-owned array receiving ROVER_CANDIDATE_SIZE values
 *                 per candidate in the ROVER_CANDIDATE_* order, or NULL to
 *                 ask only for the count.
 * @param len Length of @p out: at least candidate_sites *
 *            ROVER_CANDIDATE_SIZE, or 0 when @p out is NULL.
 * @param[out] count Receives the number of candidates (may be NULL).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT for a short @p out;
 *         ROVER_E_STATE if the rover is not choosing. Nothing is written on
 *         failure.
 */
ROVER_API int rover_sim_candidates(const rover_sim *sim, double *out, size_t len, size_t *count);

/**
 * @brief Drive to candidate @p candidate: the leave step that
 *        rover_sim_depart() started.
 * @param sim The simulator; it must be choosing.
 * @param candidate Index of the candidate, below the model's candidate_sites.
 * @param[out] reward Receives the reward of the step: the value of the site
 *                    left (may be NULL).
 * @param[out] done Receives 1 if the day ended during the drive, else 0 (may
 *                  be NULL).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT for an index out of range;
 *         ROVER_E_STATE if the rover is not choosing. Nothing changes on
 *         failure.
 */
ROVER_API int rover_sim_leave_to(rover_sim *sim, size_t candidate, double *reward, int *done);

/**
 * @brief The candidate a policy drives to, while the rover is choosing.
 *
 * A solver policy of a model with candidate_sites > 1 chooses the candidate
 * of largest bound on its arrival value (docs/solver.md, "Candidate
 * sites"), as the evaluation engine runs it; every other policy drives to
 * the default candidate (the most important, the lowest index among equals),
 * as rover_sim_step(ROVER_ACTION_LEAVE) does. Stepping a policy with
 * rover_policy_act(), a leave is then rover_sim_depart() followed by
 * rover_sim_leave_to() of this candidate.
 * @param policy The policy.
 * @param sim The simulator; it must be choosing. The simulator is not changed.
 * @param[out] out Receives the candidate's index.
 * @return ROVER_OK; ROVER_E_STATE if the rover is not choosing;
 *         ROVER_E_MISMATCH for a solver policy solved for another model
 *         variant; ROVER_E_INVALID_ARGUMENT (NULL).
 */
ROVER_API int rover_policy_candidate(const rover_policy *policy, const rover_sim *sim, size_t *out);

/**
 * @brief The rover's posterior over the current site's difficulty.
 *
 * Exact Bayes over the three difficulties from the uniform prior, the
 * arrival indication and the outcomes of the completed spectrometer runs at
 * the site (docs/model.md, "Hidden difficulty", gives the arithmetic).
 * @param sim The simulator.
 * @param[out] out Caller-owned array receiving the probabilities of easy,
 *                 medium and hard (they sum to 1 up to rounding).
 * @param len Length of @p out; must be at least ROVER_BELIEF_SIZE.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT for a short @p out or a model
 *         with hidden_difficulty = 0 (the difficulty is observed). Nothing is
 *         written on failure.
 */
ROVER_API int rover_sim_belief(const rover_sim *sim, double *out, size_t len);

/**
 * @brief The site counts the belief is computed from.
 * @param sim The simulator.
 * @param[out] failed Receives the completed spectrometer runs without
 *                    satisfactory data at the current site (may be NULL).
 * @param[out] satisfactory Receives those with satisfactory data (may be NULL).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT for a model with
 *         hidden_difficulty = 0.
 */
ROVER_API int rover_sim_spectrometer_runs(const rover_sim *sim, uint32_t *failed, uint32_t *satisfactory);

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_EXPERIMENTAL */

#endif /* ROVER_MDP_VARIANTS_H */
