// Two-sample t-tests and intervals, on Boost.Math's Student t distribution.
#pragma once

#include "eval/evaluate.hpp"

namespace rover {

struct TTest {
    Summary a, b;
    double difference, t, df, p_value, ci_low, ci_high, confidence;
};

// welch = false: Student's pooled-variance test.
TTest ttest(const Summary &a, const Summary &b, bool welch, double confidence);
// Paired test on the per-episode differences of two policies run on the
// same episodes: t = mean(d) / (sd(d) / sqrt(n)), n - 1 degrees of freedom.
TTest paired_ttest(const PairedSummary &s, double confidence);
double t_two_sided_p(double t, double df);
double t_quantile(double p, double df);

}  // namespace rover
