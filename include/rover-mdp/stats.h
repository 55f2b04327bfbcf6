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
    ROVER_TTEST_WELCH = 1    /**< Welch's test with unequal variances and Welch-Satterthwaite degrees of freedom. */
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

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_STATS_H */
