/**
 * @file policy.h
 * @brief State abstraction and policies of the restricted two-action view.
 *
 * An abstraction maps a full state to one of a finite number of abstract
 * states. The paper's abstraction has 6 time bins x 10 importance values = 60
 * states; the number of time bins is configurable, and battery, storage and
 * difficulty may be binned too. The abstract state index is
 * ((((t * B + b) * S + s) * D + d) * 10 + importance), where t, b, s, d are
 * the time, battery, storage and difficulty bins and T, B, S, D their counts
 * (a count of 1 ignores that variable). Time bin 0 is the start of the day.
 *
 * A policy chooses, on arrival at a site, between ROVER_CHOICE_INVESTIGATE
 * and ROVER_CHOICE_LEAVE.
 *
 * Thread safety: abstractions and threshold and tabular policies are
 * immutable and may be shared by any number of threads. A callback policy is
 * called from whichever thread evaluates it; see rover_policy_create_callback().
 */
#ifndef ROVER_MDP_POLICY_H
#define ROVER_MDP_POLICY_H

#include "rover-mdp/common.h"
#include "rover-mdp/model.h"
#include "rover-mdp/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Number of importance values (0..9); the last factor of every abstraction. */
#define ROVER_IMPORTANCE_LEVELS 10

/** Largest number of bins allowed for any one variable of an abstraction. */
#define ROVER_MAX_BINS 1024

/** Largest number of abstract states an abstraction may have (1048576 before release 1.2). */
#define ROVER_MAX_ABSTRACT_STATES 10000000

/** Opaque abstraction handle. */
typedef struct rover_abstraction rover_abstraction;

/**
 * @brief Create an abstraction.
 *
 * Bins split each variable's range into equal parts: time over
 * [0, day_length] of elapsed time, battery over [0, battery_capacity],
 * storage over the integers 0..storage_capacity, difficulty over its three
 * values (difficulty_bins must be 1 or 3).
 * @param[out] out Receives the handle, owned by the caller (release it with
 *                 rover_abstraction_destroy()). Untouched on failure.
 * @param model The model whose ranges the bins split (borrowed for the call).
 * @param time_bins Number of time bins, 1..ROVER_MAX_BINS (paper: 6).
 * @param battery_bins Number of battery bins, 1..ROVER_MAX_BINS (paper: 1).
 * @param storage_bins Number of storage bins, 1..storage_capacity + 1 (paper: 1).
 * @param difficulty_bins 1 or 3 (paper: 1).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (the message names the count);
 *         ROVER_E_LIMIT when the product exceeds ROVER_MAX_ABSTRACT_STATES.
 */
ROVER_API int rover_abstraction_create(rover_abstraction **out, const rover_model *model,
                                       uint32_t time_bins, uint32_t battery_bins,
                                       uint32_t storage_bins, uint32_t difficulty_bins);

/**
 * @brief Release an abstraction. Policies and learners made with it stay valid.
 * @param abstraction The handle, or NULL (then nothing happens).
 */
ROVER_API void rover_abstraction_destroy(rover_abstraction *abstraction);

/**
 * @brief Number of abstract states.
 * @param abstraction The abstraction.
 * @param[out] out Receives the count.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_abstraction_state_count(const rover_abstraction *abstraction, size_t *out);

/**
 * @brief Bin counts of an abstraction.
 * @param abstraction The abstraction.
 * @param[out] bins Caller-owned array of 4 receiving time, battery, storage
 *                  and difficulty bin counts.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_abstraction_bins(const rover_abstraction *abstraction, uint32_t bins[4]);

/**
 * @brief Abstract state of a full state given as an observation array.
 * @param abstraction The abstraction.
 * @param obs ROVER_OBS_SIZE values as written by rover_sim_observe().
 * @param len Length of @p obs, at least ROVER_OBS_SIZE.
 * @param[out] out Receives the abstract state index.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (short array, value outside its domain).
 */
ROVER_API int rover_abstraction_index(const rover_abstraction *abstraction, const double *obs,
                                      size_t len, size_t *out);

/**
 * @brief Abstract state of a simulator's current state.
 * @param abstraction The abstraction; it must have been made with a model
 *                    whose ranges match the simulator's.
 * @param sim The simulator.
 * @param[out] out Receives the abstract state index.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT; ROVER_E_MISMATCH when the
 *         abstraction was made for a model with other ranges.
 */
ROVER_API int rover_abstraction_index_sim(const rover_abstraction *abstraction, const rover_sim *sim,
                                          size_t *out);

/** Opaque policy handle. */
typedef struct rover_policy rover_policy;

/**
 * @brief Signature of a user-supplied policy.
 * @param obs The full state, ROVER_OBS_SIZE values (borrowed for the call).
 * @param obs_len ROVER_OBS_SIZE.
 * @param abstract_state Index of the state under the policy's abstraction.
 * @param user_data The pointer given to rover_policy_create_callback().
 * @return ROVER_CHOICE_INVESTIGATE or ROVER_CHOICE_LEAVE; any other value
 *         stops the evaluation with ROVER_E_CALLBACK.
 */
typedef int (*rover_policy_fn)(const double *obs, size_t obs_len, size_t abstract_state, void *user_data);

/**
 * @brief Create a threshold policy: investigate iff importance >= @p threshold.
 * @param[out] out Receives the handle, owned by the caller (release it with
 *                 rover_policy_destroy()). Untouched on failure.
 * @param threshold 0..10 (10 never investigates).
 * @return ROVER_OK, ROVER_E_INVALID_ARGUMENT or ROVER_E_NO_MEMORY.
 */
ROVER_API int rover_policy_create_threshold(rover_policy **out, int threshold);

/**
 * @brief Create a tabular policy: one choice per abstract state.
 * @param[out] out Receives the handle, owned by the caller. Untouched on failure.
 * @param abstraction The abstraction (copied; the handle is borrowed for the call).
 * @param choices Array of rover_choice values, one per abstract state (copied).
 * @param len Length of @p choices; must equal the abstraction's state count.
 * @return ROVER_OK, ROVER_E_INVALID_ARGUMENT (wrong length, a value that is
 *         not a choice) or ROVER_E_NO_MEMORY.
 */
ROVER_API int rover_policy_create_tabular(rover_policy **out, const rover_abstraction *abstraction,
                                          const int32_t *choices, size_t len);

/**
 * @brief Create a policy that calls @p fn for every decision.
 *
 * An evaluation may call @p fn from several threads at once when it is run
 * with more than one thread; pass threads = 1 to rover_evaluate() if @p fn is
 * not thread-safe. @p user_data must outlive the policy.
 * @param[out] out Receives the handle, owned by the caller. Untouched on failure.
 * @param abstraction The abstraction whose index is passed to @p fn (copied).
 * @param fn The callback.
 * @param user_data Passed to every call of @p fn (may be NULL).
 * @return ROVER_OK, ROVER_E_INVALID_ARGUMENT or ROVER_E_NO_MEMORY.
 */
ROVER_API int rover_policy_create_callback(rover_policy **out, const rover_abstraction *abstraction,
                                           rover_policy_fn fn, void *user_data);

/**
 * @brief Release a policy.
 * @param policy The handle, or NULL (then nothing happens).
 */
ROVER_API void rover_policy_destroy(rover_policy *policy);

/** Kinds of policy, as reported by rover_policy_kind(). */
typedef enum rover_policy_kind {
    ROVER_POLICY_THRESHOLD = 0, /**< Made by rover_policy_create_threshold(). */
    ROVER_POLICY_TABULAR = 1,   /**< A table over abstract states. */
    ROVER_POLICY_CALLBACK = 2   /**< Made by rover_policy_create_callback(). */
} rover_policy_kind;

/**
 * @brief The kind of a policy.
 * @param policy The policy.
 * @param[out] out Receives a rover_policy_kind.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_policy_kind_get(const rover_policy *policy, int *out);

/**
 * @brief The choice a policy makes in a simulator's current state.
 * @param policy The policy.
 * @param sim The simulator.
 * @param[out] out Receives a rover_choice.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT; ROVER_E_MISMATCH when the
 *         policy's abstraction was made for a model with other ranges;
 *         ROVER_E_CALLBACK if a callback policy returned an invalid value.
 */
ROVER_API int rover_policy_choose(const rover_policy *policy, const rover_sim *sim, int *out);

/**
 * @brief Number of abstract states of a tabular or callback policy.
 * @param policy The policy.
 * @param[out] out Receives the count (0 for a threshold policy).
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_policy_state_count(const rover_policy *policy, size_t *out);

/**
 * @brief Copy a tabular policy's table.
 * @param policy A tabular policy.
 * @param[out] out Caller-owned array receiving one rover_choice per abstract state.
 * @param len Length of @p out; at least the policy's state count.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (short buffer, not tabular).
 */
ROVER_API int rover_policy_table(const rover_policy *policy, int32_t *out, size_t len);

/**
 * @brief The lowest importance investigated in each time bin.
 *
 * For each time bin t, the smallest importance i such that the policy
 * investigates (t, i) (10 if it investigates none); with battery, storage or
 * difficulty bins, the state with all other bins 0 is used. A threshold
 * policy reports its threshold in every bin.
 * @param policy A threshold or tabular policy.
 * @param[out] out Caller-owned array receiving one value per time bin.
 * @param len Length of @p out; at least the number of time bins (1 for a
 *            threshold policy).
 * @param[out] time_bins Receives the number of values written (may be NULL).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (short buffer, callback policy).
 */
ROVER_API int rover_policy_thresholds(const rover_policy *policy, int32_t *out, size_t len,
                                      size_t *time_bins);

/**
 * @brief Copy the abstraction of a tabular or callback policy.
 * @param policy The policy.
 * @param[out] out Receives a new abstraction handle, owned by the caller.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT for a threshold policy.
 */
ROVER_API int rover_policy_abstraction(const rover_policy *policy, rover_abstraction **out);

/** Flag for rover_policy_load(): accept a file made for another model, with a warning. */
#define ROVER_LOAD_ALLOW_MODEL_MISMATCH 1u

/**
 * @brief Save a threshold or tabular policy as versioned JSON, atomically.
 *
 * The file records the format version, the abstraction and the fingerprint
 * of @p model (see docs/formats.md). A solver policy (kind 3, from the
 * experimental rover-mdp/solver.h) is saved in the solver-policy format of
 * docs/solver.md, which rover_policy_load() reads too.
 * A destination that exists and is not a regular file (a device, FIFO,
 * socket or directory, or a symlink to one) is refused with ROVER_E_IO and
 * left alone; an empty path is ROVER_E_INVALID_ARGUMENT. The temporary file
 * is ".rover-tmp.PID.N.NAME" in the destination's directory (see
 * docs/hardening.md: a process killed during the save leaves it there).
 * @param policy The policy.
 * @param model The model the policy is meant for.
 * @param path Destination path.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT (callback policy; a solver
 *         policy with a value that is not finite: nothing is written);
 *         ROVER_E_MISMATCH (a tabular policy whose abstraction does not fit
 *         @p model); ROVER_E_LIMIT (the file would exceed the loaders' size
 *         limit; nothing is written); ROVER_E_IO.
 */
ROVER_API int rover_policy_save(const rover_policy *policy, const rover_model *model, const char *path);

/**
 * @brief Load a policy saved by rover_policy_save() or by a learner.
 *
 * The file is validated completely before anything is built: the format
 * and version, every size against the abstraction it names, every value.
 * If its model fingerprint differs from @p model's, loading fails with
 * ROVER_E_MISMATCH unless @p flags has ROVER_LOAD_ALLOW_MODEL_MISMATCH, in
 * which case the policy is loaded and a warning is left in
 * rover_last_error().
 * @param[out] out Receives the policy, owned by the caller. Untouched on failure.
 * @param model The model the policy will be used with.
 * @param path The file.
 * @param flags 0 or ROVER_LOAD_ALLOW_MODEL_MISMATCH.
 * @return ROVER_OK; ROVER_E_IO; ROVER_E_PARSE; ROVER_E_MISMATCH; ROVER_E_LIMIT.
 */
ROVER_API int rover_policy_load(rover_policy **out, const rover_model *model, const char *path,
                                uint32_t flags);


/** Version of rover_load_report these headers describe. */
#define ROVER_LOAD_REPORT_VERSION 1

/**
 * @brief What a successful load has to report (ROVER_MDP_1.2).
 *
 * The caller sets @c version (ROVER_LOAD_REPORT_INIT); the loader fills the
 * rest. The *_ext loaders report through this struct only: a successful call
 * never leaves a message in rover_last_error().
 */
typedef struct rover_load_report {
    unsigned int version;        /**< In: ROVER_LOAD_REPORT_VERSION. */
    /** Out: 1 when the file was made for another model (its fingerprint
        differs from the model's), which ROVER_LOAD_ALLOW_MODEL_MISMATCH
        allowed; 0 otherwise. */
    int model_mismatch;
    uint64_t file_fingerprint;   /**< Out: the model fingerprint the file records (0 if it is not 16 hex digits). */
    uint64_t model_fingerprint;  /**< Out: the fingerprint of the model given to the loader. */
    char message[512];           /**< Out: a sentence on what there is to report, NUL-terminated; empty when nothing. */
} rover_load_report;

/** Initialiser of rover_load_report. */
#define ROVER_LOAD_REPORT_INIT {ROVER_LOAD_REPORT_VERSION, 0, 0, 0, {0}}

/**
 * @brief Load a policy, reporting a model mismatch through @p report
 *        instead of the error channel.
 *
 * Exactly rover_policy_load(), except that on success rover_last_error() is
 * left as it was and what there is to report is in @p report.
 * @param[out] out Receives the policy, owned by the caller. Untouched on failure.
 * @param model The model the policy will be used with.
 * @param path The file.
 * @param flags 0 or ROVER_LOAD_ALLOW_MODEL_MISMATCH.
 * @param[in,out] report Its @c version set by the caller; filled on success. May be NULL.
 * @return As rover_policy_load(); ROVER_E_INVALID_ARGUMENT for an unknown report version.
 */
ROVER_API int rover_policy_load_ext(rover_policy **out, const rover_model *model, const char *path, uint32_t flags,
                                    rover_load_report *report);

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_POLICY_H */
