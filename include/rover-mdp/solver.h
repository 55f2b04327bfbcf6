/**
 * @file solver.h
 * @brief Experimental: a dynamic-programming solver of the full model with a
 *        certified bracket on the optimal value (docs/solver.md).
 *
 * The solver splits time remaining and battery into cells and computes, per
 * cell, a value no policy of the continuous model can beat from any state of
 * the cell: the value at the start state is an upper bound on the optimum.
 * Its greedy policy, simulated, gives the lower bound. Two action sets: the
 * two-action view (leave or investigate on arrival) and the four primitive
 * actions.
 *
 * Declared only when ROVER_MDP_EXPERIMENTAL is defined; exported under the
 * version node ROVER_MDP_EXPERIMENTAL, outside the ABI promise.
 */
#ifndef ROVER_MDP_SOLVER_H
#define ROVER_MDP_SOLVER_H

#include "rover-mdp/common.h"
#include "rover-mdp/evaluate.h"
#include "rover-mdp/model.h"
#include "rover-mdp/policy.h"
#include "rover-mdp/sim.h"

#if defined(ROVER_MDP_EXPERIMENTAL)

#ifdef __cplusplus
extern "C" {
#endif

/** Kind reported by rover_policy_kind_get() for a solver's greedy policy. */
#define ROVER_POLICY_SOLVER 3

/** The action sets of the solver. */
typedef enum rover_solver_actions {
    ROVER_SOLVER_MACRO = 0,    /**< Leave or investigate on arrival (the paper's two-action view). */
    ROVER_SOLVER_PRIMITIVE = 1 /**< The four primitive actions at every step. */
} rover_solver_actions;

/** The version of rover_solver_options this header describes (2: with belief_runs). */
#define ROVER_SOLVER_OPTIONS_VERSION 2

/**
 * Options of a solve. Initialise with ROVER_SOLVER_OPTIONS_INIT or
 * rover_solver_options_init(), then change the fields you need: the
 * version field lets later releases add fields.
 */
typedef struct rover_solver_options {
    unsigned int version; /**< ROVER_SOLVER_OPTIONS_VERSION. */
    int actions;          /**< A rover_solver_actions value. */
    double time_step;     /**< Time cell width in hours, positive and finite. */
    double battery_step;  /**< Battery cell width in Ah, positive and finite. */
    uint32_t threads;     /**< Threads, 0 (one per core) to ROVER_MAX_THREADS; results do not depend on it. */
    uint64_t memory_limit; /**< A grid whose estimate exceeds this many bytes is refused before allocation. */
    /** Version 2: with hidden_difficulty, the failed spectrometer runs the
        belief counts before the bound reveals the difficulty (docs/solver.md,
        "Hidden difficulty"), 1 to 64; ignored otherwise. A caller built
        against version 1 gets 6. */
    uint32_t belief_runs;
} rover_solver_options;

/** Default options: primitive actions, 1/32 h x 0.1 Ah cells, one thread per core, 2 GB, 6 belief runs. */
#define ROVER_SOLVER_OPTIONS_INIT {ROVER_SOLVER_OPTIONS_VERSION, ROVER_SOLVER_PRIMITIVE, 0.03125, 0.1, 0u, 2000000000ull, 6u}

/**
 * @brief Fill @p opts with the defaults of ROVER_SOLVER_OPTIONS_INIT.
 * @param[out] opts The options to initialise: a struct of @p version's
 *             layout (version 1 writes only the fields of version 1).
 * @param version ROVER_SOLVER_OPTIONS_VERSION, or 1 (a caller built against
 *                the first header).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (NULL, unknown version).
 */
ROVER_API int rover_solver_options_init(rover_solver_options *opts, unsigned int version);

/** The solver's named grids (docs/solver.md, "Presets"). */
typedef enum rover_solver_precision {
    ROVER_SOLVER_PRECISION_DEFAULT = 0, /**< The default grid, 1/32 h x 0.1 Ah (ROVER_SOLVER_OPTIONS_INIT's). */
    ROVER_SOLVER_PRECISION_FINE = 1     /**< A finer grid per action set: a tighter bracket in minutes, up to about 1.4 GB. */
} rover_solver_precision;

/**
 * @brief Set @p opts' time_step and battery_step to a preset's grid for its
 *        action set (opts->actions); every other field is left as it is.
 *
 * Set a step after this call to override the preset's.
 * @param opts Initialised options (rover_solver_options_init()), their
 *             action set chosen.
 * @param precision A rover_solver_precision value.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (NULL, unknown version, action
 *         set or precision; @p opts is then unchanged).
 */
ROVER_API int rover_solver_options_preset(rover_solver_options *opts, int precision);

/** Opaque solver handle. */
typedef struct rover_solver rover_solver;

/**
 * @brief Create a solver for a model (nothing is solved yet).
 * @param[out] out Receives the handle, owned by the caller (release it with
 *                 rover_solver_destroy()). Untouched on failure.
 * @param model The model (a snapshot is kept).
 * @param opts The options (copied).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (NULL, unknown version or
 *         action set, steps not positive and finite, a model the solver
 *         does not cover); ROVER_E_LIMIT (the memory estimate exceeds
 *         opts->memory_limit; the message gives the estimate).
 */
ROVER_API int rover_solver_create(rover_solver **out, const rover_model *model, const rover_solver_options *opts);

/**
 * @brief Release a solver. Policies obtained from it stay valid.
 * @param solver The handle, or NULL (then nothing happens).
 */
ROVER_API void rover_solver_destroy(rover_solver *solver);

/**
 * @brief Bytes a solve with these options would allocate (nothing is allocated).
 * @param model The model.
 * @param opts The options.
 * @param[out] out Receives the estimate.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_solver_memory_estimate(const rover_model *model, const rover_solver_options *opts,
                                           uint64_t *out);

/**
 * @brief Whether the greedy policy of this solver could be saved, checked
 *        before solving: a grid whose solver-policy file would exceed the
 *        file size limit whatever its policy (its values alone) is refused.
 * @param solver A solver (run or not).
 * @return ROVER_OK (the file may still exceed the limit through its policy
 *         table: rover_policy_save() then fails with ROVER_E_LIMIT);
 *         ROVER_E_LIMIT (the message gives the size); ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_solver_check_save(const rover_solver *solver);

/**
 * @brief Progress of a solve.
 * @param fraction Fraction of the time slices done, in (0, 1].
 * @param user_data The pointer given to rover_solver_run().
 * @return 0 to go on, anything else to cancel.
 */
typedef int (*rover_solver_progress_fn)(double fraction, void *user_data);

/**
 * @brief Solve (again, replacing an earlier solution).
 * @param solver The solver.
 * @param progress Called after each time slice, or NULL.
 * @param user_data Passed to @p progress.
 * @return ROVER_OK; ROVER_E_CANCELLED (the callback asked to stop; the
 *         solver keeps its earlier solution, if any); ROVER_E_NO_MEMORY.
 */
ROVER_API int rover_solver_run(rover_solver *solver, rover_solver_progress_fn progress, void *user_data);

/**
 * @brief The certified upper bound on the optimal value of the start state.
 * @param solver A solver that has run.
 * @param[out] out Receives the bound.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT; ROVER_E_STATE (not run yet).
 */
ROVER_API int rover_solver_upper(const rover_solver *solver, double *out);

/**
 * @brief The lower bound: the greedy policy simulated for @p episodes episodes.
 *
 * Equivalent to rover_evaluate() of rover_solver_lookahead_policy() where
 * the lookahead covers the model (the base model, both action sets; the
 * macro set with investigate_max_spectrometer_runs 0), computing its value
 * pass first if it has not run; otherwise of rover_solver_policy() (the
 * stored choice; rover_solver_lookahead_stats() then says ROVER_E_STATE).
 * The result is also kept for rover_solver_bracket(). docs/solver.md
 * reserves seed 2501 for the lower bounds it reports.
 * @param solver A solver that has run.
 * @param episodes Number of episodes, 1..ROVER_MAX_EPISODES.
 * @param seed Seed of the episodes.
 * @param threads Threads, 0 to ROVER_MAX_THREADS.
 * @param[out] out Receives the statistics of the returns.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT; ROVER_E_STATE (not run yet).
 */
ROVER_API int rover_solver_lower(rover_solver *solver, uint64_t episodes, uint64_t seed, uint32_t threads,
                                 rover_summary *out);

/**
 * @brief The bracket: the upper bound and the last lower bound computed.
 * @param solver A solver whose rover_solver_lower() has been called.
 * @param[out] upper Receives the upper bound.
 * @param[out] lower Receives the lower bound's statistics.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT; ROVER_E_STATE (no lower bound yet).
 */
ROVER_API int rover_solver_bracket(const rover_solver *solver, double *upper, rover_summary *lower);

/**
 * @brief The greedy policy as an ordinary policy handle (kind ROVER_POLICY_SOLVER).
 *
 * It can be evaluated, compared, saved with rover_policy_save() and loaded
 * with rover_policy_load(). A macro policy also answers rover_policy_choose();
 * a primitive one answers rover_policy_act() only.
 * @param solver A solver that has run.
 * @param[out] out Receives the policy, owned by the caller.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT; ROVER_E_STATE (not run yet).
 */
ROVER_API int rover_solver_policy(const rover_solver *solver, rover_policy **out);

/**
 * @brief Set the grid of the lookahead policy's value pass (docs/solver.md,
 *        "The lower bound"). Experimental: may change or disappear in any release.
 *
 * The pass is an interpolating dynamic programme over nodes time_step h
 * apart in time remaining and battery_step a apart in battery (each
 * rounded to divide the day's length and the capacity exactly); it runs
 * when the lookahead policy is first needed and is kept until the next
 * rover_solver_run() or rover_solver_set_lookahead().
 * @param solver The solver.
 * @param time_step Hours, at most the shortest action duration; 0 for the
 *                  default: the action set's (1/32 macro, 0.01 primitive)
 *                  or the solve's time step, whichever is longer.
 * @param battery_step Ah; 0 for the default: the action set's (0.1 macro,
 *                  0.05 primitive) or the solve's battery step, whichever is longer.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (steps not positive and
 *         finite or too long, a model the lookahead does not cover; the
 *         message names the parameter); ROVER_E_LIMIT (the table's size
 *         exceeds the solver's memory_limit; the message gives it).
 */
ROVER_API int rover_solver_set_lookahead(rover_solver *solver, double time_step, double battery_step);

/**
 * @brief The lookahead policy as a policy handle (kind ROVER_POLICY_SOLVER).
 *        Experimental: may change or disappear in any release.
 *
 * At the exact continuous state it takes a one-step Bellman lookahead over
 * the action's duration and outcomes with the successors' values
 * interpolated in the value pass's table (run now if needed); a macro
 * policy chooses on arrival, a primitive one the four actions. It can be
 * evaluated, compared, simulated and used wherever a solver policy can,
 * except rover_policy_save() (ROVER_E_INVALID_ARGUMENT: it reads a table
 * of hundreds of MB; save rover_solver_policy() instead).
 * @param solver A solver that has run.
 * @param[out] out Receives the policy, owned by the caller.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (a model the lookahead does
 *         not cover); ROVER_E_STATE (not run yet); ROVER_E_LIMIT.
 */
ROVER_API int rover_solver_lookahead_policy(rover_solver *solver, rover_policy **out);

/**
 * @brief The lookahead's value pass: its time, its table's size and its
 *        steps (after rounding). Experimental: may change or disappear in any release.
 * @param solver A solver whose lookahead pass has run.
 * @param[out] seconds Receives the pass's seconds, or NULL.
 * @param[out] bytes Receives the table's bytes, or NULL.
 * @param[out] steps Caller-owned array of 2 receiving h and a, or NULL.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT; ROVER_E_STATE (the pass has not run).
 */
ROVER_API int rover_solver_lookahead_stats(const rover_solver *solver, double *seconds, uint64_t *bytes,
                                           double steps[2]);

/**
 * @brief The grid's dimensions.
 * @param solver A solver that has run.
 * @param[out] dims Caller-owned array of 4 receiving the time cells, the
 *                  battery cells, the storage levels and the local states
 *                  per cell of the policy table (180 primitive, 30 macro).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT; ROVER_E_STATE.
 */
ROVER_API int rover_solver_grid(const rover_solver *solver, uint32_t dims[4]);

/**
 * @brief Copy the upper bound on the value at arrival at a site, per cell.
 *
 * Entry ((k * battery_cells + j) * storage_levels + s) bounds the value of
 * arriving at a site (before its type is drawn, averaged over the 30 types)
 * with time remaining in (k h, (k+1) h], battery in [j a, (j+1) a) and s free
 * storage units.
 * @param solver A solver that has run.
 * @param[out] out Caller-owned array.
 * @param len Length of @p out, at least the number of cells.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (short buffer); ROVER_E_STATE.
 */
ROVER_API int rover_solver_value(const rover_solver *solver, double *out, size_t len);

/**
 * @brief Copy the greedy policy's table.
 *
 * Entry (cell * locals + l): for the primitive set a rover_action, with
 * l = ((pictures * 2 + spectrometer) * 3 + difficulty) * 10 + importance;
 * for the macro set a rover_choice, with l = difficulty * 10 + importance.
 * The cell index is that of rover_solver_value().
 * @param solver A solver that has run.
 * @param[out] out Caller-owned array.
 * @param len Length of @p out, at least cells x locals.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (short buffer); ROVER_E_STATE.
 */
ROVER_API int rover_solver_policy_table(const rover_solver *solver, uint8_t *out, size_t len);

/**
 * @brief Facts of the last run.
 * @param solver A solver that has run.
 * @param[out] seconds Receives the wall-clock time of the solve (may be NULL).
 * @param[out] memory_bytes Receives the bytes it allocated (may be NULL).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT; ROVER_E_STATE.
 */
ROVER_API int rover_solver_stats(const rover_solver *solver, double *seconds, uint64_t *memory_bytes);

/**
 * @brief The primitive action a policy takes in a simulator's current state.
 *
 * A solver policy answers from the full state; a two-action policy (threshold,
 * tabular, callback, macro solver) answers with the first primitive action of
 * its decision: LEAVE for leave, otherwise the investigate macro's next step.
 * @param policy The policy.
 * @param sim The simulator.
 * @param[out] out Receives a rover_action.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT; ROVER_E_MISMATCH; ROVER_E_CALLBACK.
 */
ROVER_API int rover_policy_act(const rover_policy *policy, const rover_sim *sim, int *out);

/** Largest number of cell states (cells x 180) rover_solver_export() writes. */
#define ROVER_SOLVER_EXPORT_MAX_STATES 2000000u

/**
 * @brief Write the optimistic MDP of a primitive solver's grid as sparse text.
 *
 * Value iteration of the written MDP gives the solver's values exactly
 * (docs/solver.md, "The exported MDP", documents the format). Meant for
 * coarse grids and outside checks; the solver need not have run.
 * The text is streamed through the library's atomic save (as
 * rover_policy_save()): a temporary beside @p path, renamed over it once
 * complete, so a failed export (a full disk) leaves the old file whole; a
 * device, FIFO or directory at @p path is refused with ROVER_E_IO.
 * @param solver A solver of the primitive action set.
 * @param path Destination file (replaced atomically).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (NULL, macro action set, an
 *         empty path); ROVER_E_LIMIT (more than
 *         ROVER_SOLVER_EXPORT_MAX_STATES cell states: nothing is written);
 *         ROVER_E_IO.
 */
ROVER_API int rover_solver_export(const rover_solver *solver, const char *path);

/**
 * @brief The action set a policy decides in.
 * @param policy The policy.
 * @param[out] out Receives ROVER_SOLVER_PRIMITIVE for a primitive solver
 *                 policy, ROVER_SOLVER_MACRO for every other policy (they
 *                 decide on arrival, between leave and investigate).
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_policy_action_set(const rover_policy *policy, int *out);

/**
 * @brief The grid of a solver policy (kind ROVER_POLICY_SOLVER).
 * @param policy A solver policy.
 * @param[out] steps Caller-owned array of 2 receiving the time step (h) and the battery step (Ah).
 * @param[out] dims Caller-owned array of 4 receiving the dimensions, as rover_solver_grid().
 * @param[out] upper Receives the upper bound the solve certified (may be NULL).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (NULL, not a solver policy).
 */
ROVER_API int rover_policy_solver_grid(const rover_policy *policy, double steps[2], uint32_t dims[4], double *upper);

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_EXPERIMENTAL */

#endif /* ROVER_MDP_SOLVER_H */
