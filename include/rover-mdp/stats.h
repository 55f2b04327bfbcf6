/**
 * @file stats.h
 * @brief Two-sample t-tests and confidence intervals for comparing policies.
 *
 * p-values and quantiles come from the Student t distribution of Boost.Math.
 */
#ifndef ROVER_MDP_STATS_H
#define ROVER_MDP_STATS_H

#include "rover-mdp/common.h"
#include "rover-mdp/evaluate.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Which two-sample t-test to run. */
typedef enum rover_ttest_kind {
    ROVER_TTEST_STUDENT = 0, /**< Student's test with pooled (equal) variances: the paper's "standard" test. */
    ROVER_TTEST_WELCH = 1,   /**< Welch's test with unequal variances and Welch-Satterthwaite degrees of freedom. */
    /** Paired test on per-episode differences, for two policies run on the
        same episodes (common random numbers); only rover_compare_ext()
        takes it (ROVER_MDP_1.2). */
    ROVER_TTEST_PAIRED = 2
} rover_ttest_kind;

/** Result of a two-sample t-test of A against B. The layout is frozen within an ABI major. */
typedef struct rover_ttest_result {
    rover_summary a;     /**< Statistics of sample A. */
    rover_summary b;     /**< Statistics of sample B. */
    double difference;   /**< mean(A) - mean(B). */
    double t;            /**< The t statistic of the difference. */
    double df;           /**< Degrees of freedom. */
    double p_value;      /**< Two-sided p-value. */
    double ci_low;       /**< Lower end of the confidence interval of the difference. */
    double ci_high;      /**< Upper end of the confidence interval of the difference. */
    double confidence;   /**< Confidence level of the interval, such as 0.95. */
} rover_ttest_result;

/**
 * @brief Two-sample t-test from summary statistics.
 * @param a Statistics of sample A (episodes >= 2).
 * @param b Statistics of sample B (episodes >= 2).
 * @param kind A rover_ttest_kind.
 * @param confidence Confidence level of the interval, in (0, 1).
 * @param[out] out Receives the result. Untouched on failure.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (also when both variances are 0).
 */
ROVER_API int rover_ttest_summary(const rover_summary *a, const rover_summary *b, int kind,
                                  double confidence, rover_ttest_result *out);

/**
 * @brief Two-sample t-test of two arrays of values.
 * @param a Sample A.
 * @param na Its size, at least 2.
 * @param b Sample B.
 * @param nb Its size, at least 2.
 * @param kind A rover_ttest_kind.
 * @param confidence Confidence level of the interval, in (0, 1).
 * @param[out] out Receives the result. Untouched on failure.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_ttest(const double *a, size_t na, const double *b, size_t nb, int kind,
                          double confidence, rover_ttest_result *out);

/**
 * @brief Confidence interval of a mean, from the t distribution with n - 1
 *        degrees of freedom.
 * @param s Statistics of the sample (episodes >= 2).
 * @param confidence Confidence level, in (0, 1).
 * @param[out] low Receives the lower end.
 * @param[out] high Receives the upper end.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_mean_ci(const rover_summary *s, double confidence, double *low, double *high);

/**
 * @brief Two-sided tail probability P(|T| >= |t|) of Student's t distribution.
 * @param t The statistic (finite).
 * @param df Degrees of freedom, > 0.
 * @param[out] out Receives the probability.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_t_two_sided_p(double t, double df, double *out);

/**
 * @brief Compare two policies under one protocol and test the difference.
 *
 * Policy A is evaluated on episodes (seed, 0..n-1) and policy B on the
 * independent episodes (seed + 1, 0..n-1), so the samples are independent
 * as the t-test assumes.
 * @param model The model.
 * @param a Policy A.
 * @param b Policy B.
 * @param episodes Episodes per policy, 2..ROVER_MAX_EPISODES.
 * @param seed Seed of policy A's episodes; B uses seed + 1.
 * @param threads As for rover_evaluate().
 * @param kind A rover_ttest_kind.
 * @param[out] out Receives the result (confidence level 0.95). Untouched on failure.
 * @return As rover_evaluate() and rover_ttest_summary().
 */
ROVER_API int rover_compare(const rover_model *model, const rover_policy *a, const rover_policy *b,
                            uint64_t episodes, uint64_t seed, uint32_t threads, int kind,
                            rover_ttest_result *out);


/** Version of rover_compare_options these headers describe. */
#define ROVER_COMPARE_OPTIONS_VERSION 1

/** Options of rover_compare_ext() (see @ref rover_options). */
typedef struct rover_compare_options {
    unsigned int version; /**< ROVER_COMPARE_OPTIONS_VERSION. */
    /** A rover_ttest_kind (default ROVER_TTEST_STUDENT). With Student or
        Welch, A runs episodes (seed, i) and B the independent episodes
        (seed + 1, i), as rover_compare() does. With ROVER_TTEST_PAIRED both
        run episodes (seed, i): common random numbers, which removes the
        day-to-day variation that the two policies share from the test. */
    int kind;
    double confidence;    /**< Level of the interval of the difference, in (0, 1) (default 0.95). */
    uint64_t seed;        /**< Seed (default 0). */
    uint32_t threads;     /**< As for rover_evaluate() (default 0); the result does not depend on it. */
} rover_compare_options;

/** Initialiser of rover_compare_options: every member at its default. */
#define ROVER_COMPARE_OPTIONS_INIT {ROVER_COMPARE_OPTIONS_VERSION, ROVER_TTEST_STUDENT, 0.95, 0, 0}

/**
 * @brief Initialise comparison options to their defaults.
 * @param[out] opts The struct to fill.
 * @param version ROVER_COMPARE_OPTIONS_VERSION.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (NULL, unknown version).
 */
ROVER_API int rover_compare_options_init(rover_compare_options *opts, unsigned int version);

/**
 * @brief Compare two policies and test the difference, with options.
 *
 * With Student or Welch and confidence 0.95 the result equals rover_compare()
 * with the same seed, threads and kind, bit for bit. With ROVER_TTEST_PAIRED
 * the result's @c a and @c b are the summaries of the two policies on the
 * same episodes, @c difference is the mean of the per-episode differences
 * A - B (mean(A) - mean(B) up to rounding), @c t, @c df = n - 1, the
 * p-value and the interval come from those differences.
 * @param model The model.
 * @param a Policy A.
 * @param b Policy B.
 * @param episodes Episodes per policy, 2..ROVER_MAX_EPISODES.
 * @param opts Options, or NULL for the defaults.
 * @param[out] out Receives the result. Untouched on failure.
 * @return As rover_compare(); ROVER_E_INVALID_ARGUMENT also when every
 *         paired difference is the same (the t statistic is undefined).
 */
ROVER_API int rover_compare_ext(const rover_model *model, const rover_policy *a, const rover_policy *b,
                                uint64_t episodes, const rover_compare_options *opts, rover_ttest_result *out);

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_STATS_H */
