/**
 * @file learners.h
 * @brief Experimental: the learners beyond the paper's first-visit Monte
 *        Carlo, behind the one learner handle (docs/learners.md).
 *
 * A learner is still created by rover_learner_create_ext(): its
 * rover_learner_options::algorithm takes the values below as well as
 * ROVER_LEARNER_MC, and its rover_learner_options::actions may be
 * ROVER_ACTIONS_PRIMITIVE for every algorithm. The trace decay of SARSA(lambda)
 * is the setting "lambda" of rover_learner_set() / rover_learner_get()
 * (in [0, 1], default 0.8). No options struct changes: the stable
 * rover_learner_options keeps its version 1 layout.
 *
 * A primitive-action learner keeps Q per (abstract state, pictures 0..2,
 * spectrometer 0/1) and rover_action: rover_learner_state_count() reports
 * 6 times the abstraction's states and rover_learner_action_count() 4; the
 * layouts of rover_learner_q() and rover_learner_visits() are
 * out[4 * s + a], s = (abstract state * 3 + pictures) * 2 + spectrometer.
 * Its greedy policy (rover_learner_policy()) has kind
 * ROVER_POLICY_TABULAR_PRIMITIVE and answers rover_policy_act() (solver.h);
 * rover_policy_choose() refuses it.
 *
 * Declared only when ROVER_MDP_EXPERIMENTAL is defined; exported under the
 * version node ROVER_MDP_EXPERIMENTAL, outside the ABI promise.
 */
#ifndef ROVER_MDP_LEARNERS_H
#define ROVER_MDP_LEARNERS_H

#include "rover-mdp/common.h"
#include "rover-mdp/learner.h"
#include "rover-mdp/policy.h"
#include "rover-mdp/sim.h"

#if defined(ROVER_MDP_EXPERIMENTAL)

#ifdef __cplusplus
extern "C" {
#endif

/** Further values of rover_learner_options::algorithm (docs/learners.md states each rule). */
typedef enum rover_learner_algorithm_experimental {
    ROVER_LEARNER_MC_EVERY = 1, /**< Every-visit Monte Carlo control ("mc-every"). */
    ROVER_LEARNER_Q = 2,        /**< Q-learning, Watkins 1989 ("q"). */
    ROVER_LEARNER_SARSA = 3,    /**< SARSA(lambda) with replacing traces ("sarsa"). */
    ROVER_LEARNER_HIERARCHICAL = 4 /**< The hierarchical weakly-coupled learner, Bernstein & Zilberstein 2001 ("hierarchical"). */
} rover_learner_algorithm_experimental;

/** Kind reported by rover_policy_kind_get() for the greedy policy of a primitive-action learner. */
#define ROVER_POLICY_TABULAR_PRIMITIVE 4

/**
 * @brief Number of actions per state of a learner's Q table.
 * @param learner The learner.
 * @param[out] out Receives 2 (the macro view: a rover_choice) or 4 (the
 *                 primitive actions: a rover_action).
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_learner_action_count(const rover_learner *learner, size_t *out);

/**
 * @brief The name of an algorithm ("mc", "mc-every", "q", "sarsa",
 *        "hierarchical"), as in
 *        learner files and on the command line.
 * @param algorithm A rover_learner_algorithm value.
 * @param[out] out Receives a static string (never freed).
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (an unknown value).
 */
ROVER_API int rover_learner_algorithm_name(int algorithm, const char **out);

/**
 * @brief The algorithm of a name (the inverse of rover_learner_algorithm_name()).
 * @param name The name.
 * @param[out] out Receives the rover_learner_algorithm value.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (an unknown name).
 */
ROVER_API int rover_learner_algorithm_parse(const char *name, int *out);

/**
 * @brief Warm start: the constrained-to-relaxed transfer the paper proposes
 *        (learn with the macro, then continue over the primitive actions).
 *
 * Sets the Q table of @p learner, a primitive-action learner that has not
 * learned yet, from the macro-action learner @p from. For every abstract
 * state i, with L = Q_from[i][leave], I = Q_from[i][investigate] and
 * m = min(L, I) - 1, and every local state (pictures p, spectrometer g):
 * Q[x][leave] = L, Q[x][picture] = I if p < 2 (and the storage bin of i
 * is not one that holds an empty storage alone) else m,
 * Q[x][spectrometer] = I if g = 0 else m, Q[x][wait] = m, with
 * x = (i * 3 + p) * 2 + g (docs/learners.md, "Warm start"). The visit counts
 * stay zero, the episode count at 0, the settings and seed as they are;
 * @p from is not changed.
 *
 * @param learner The primitive-action learner to set (episode count 0).
 * @param from The macro-action learner to copy from.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (a null handle, @p learner
 *         not primitive or already learning, @p from not macro);
 *         ROVER_E_MISMATCH (other models or other abstractions). On failure
 *         @p learner is unchanged.
 */
ROVER_API int rover_learner_warm_start(rover_learner *learner, const rover_learner *from);

/**
 * @brief Number of entries of the high-level value H of a hierarchical learner.
 *
 * H has one entry per resource state of the learner's abstraction (its
 * time x battery x storage bins, without difficulty and importance), laid
 * out as (time bin * battery bins + battery bin) * storage bins + storage bin
 * (docs/learners.md, "hierarchical").
 *
 * @param learner The learner.
 * @param[out] out Receives the number of entries; 0 for a learner of
 *                 another algorithm, which has no H.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_learner_high_count(const rover_learner *learner, size_t *out);

/**
 * @brief Copies the high-level value H of a hierarchical learner.
 * @param learner The learner.
 * @param[out] out Receives rover_learner_high_count() values.
 * @param len Capacity of @p out, at least rover_learner_high_count().
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (a null argument, @p len too
 *         small, or a learner without H).
 */
ROVER_API int rover_learner_high(const rover_learner *learner, double *out, size_t len);

/**
 * @brief Copies the update counts of H of a hierarchical learner (one per
 *        update of the entry, saturating).
 * @param learner The learner.
 * @param[out] out Receives rover_learner_high_count() counts.
 * @param len Capacity of @p out, at least rover_learner_high_count().
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (a null argument, @p len too
 *         small, or a learner without H).
 */
ROVER_API int rover_learner_high_visits(const rover_learner *learner, uint64_t *out, size_t len);

/**
 * @brief Warm start from a policy: Q set by a first-visit Monte Carlo
 *        evaluation of @p policy (docs/learners.md, "Warm start from a policy").
 *
 * Runs @p episodes days of @p policy (day i on the world stream (@p seed,
 * i), i = 0 .. episodes - 1), observed through @p learner's states and
 * actions, and sets Q[x][a] to the mean, over the days in which the pair
 * (x, a) occurs, of the return from its first occurrence to the end of the
 * day (the sum of the rewards of that decision and all later ones). Pairs
 * that never occur keep their value. A two-action policy (threshold,
 * tabular, callback, macro solver) decides on arrival; over the primitive
 * actions its investigate is observed as the macro's picture, spectrometer
 * and leave steps. A primitive policy (primitive solver, primitive learner)
 * suits a primitive-action learner only. With a potential set
 * (rover_learner_set_potential()) the returns are the shaped ones. The
 * visit counts stay zero, the episode count at 0, the settings and seed as
 * they are; @p policy is not changed.
 *
 * @param learner The learner to set (episode count 0).
 * @param policy The policy to evaluate.
 * @param episodes Days of the evaluation, 1..ROVER_MAX_EPISODES.
 * @param seed Seed of their world streams.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (a null handle, @p episodes
 *         out of range, @p learner already learning); ROVER_E_MISMATCH (a
 *         primitive policy for a macro learner, a policy made for another
 *         model); ROVER_E_CALLBACK (a callback policy's error). On failure
 *         the Q table is unchanged.
 */
ROVER_API int rover_learner_warm_start_policy(rover_learner *learner, const rover_policy *policy, uint64_t episodes,
                                              uint64_t seed);

/**
 * @brief Potential-based shaping (Ng, Harada & Russell 1999) with a solver's
 *        value as the potential (docs/learners.md, "Shaping").
 *
 * From the next episode on, the reward r of each decision is replaced by
 * r + (Phi(s') - Phi(s)), with s and s' the states at the decision and at
 * the next one, Phi(s) the solver's arrival value (rover_solver_value()) of
 * the cell of s (time remaining, battery, free storage; the cell rule of the
 * solver policy) and Phi = 0 once the day is over. Every algorithm learns
 * from the shaped rewards, so Q (read, saved, warm-started) is the shaped Q;
 * its greedy policy is the learner's policy, as without shaping. The potential is not
 * stored in learner files: a resumed run must set it again.
 *
 * @param learner The learner.
 * @param solver_policy A solver policy (kind ROVER_POLICY_SOLVER, from
 *        rover_solver_policy() or a loaded solver-policy file, macro or
 *        primitive) whose values are the potential, or NULL to stop shaping.
 *        Its table is shared, not copied; the handle may be destroyed after.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (a null learner, a policy that
 *         is not a solver policy); ROVER_E_MISMATCH (a solve of another
 *         model, or a model with a variant the solver does not cover).
 */
ROVER_API int rover_learner_set_potential(rover_learner *learner, const rover_policy *solver_policy);

/**
 * @brief The potential Phi of a simulator's current state.
 * @param learner A learner with a potential.
 * @param sim The simulator (of the learner's model).
 * @param[out] out Receives Phi of the state, 0 when the day is over.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (a null argument);
 *         ROVER_E_STATE (no potential set).
 */
ROVER_API int rover_learner_potential(const rover_learner *learner, const rover_sim *sim, double *out);

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_EXPERIMENTAL */

#endif /* ROVER_MDP_LEARNERS_H */
