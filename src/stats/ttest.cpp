#include "stats/ttest.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <string>

#include "util/error.hpp"

namespace rover {

double t_two_sided_p(double t, double df) {
    boost::math::students_t dist(df);
    return 2.0 * boost::math::cdf(boost::math::complement(dist, std::fabs(t)));
}

double t_quantile(double p, double df) {
    boost::math::students_t dist(df);
    return boost::math::quantile(dist, p);
}

TTest ttest(const Summary &a, const Summary &b, bool welch, double confidence) {
    if (a.episodes < 2 || b.episodes < 2) fail(ROVER_E_INVALID_ARGUMENT, "each sample needs at least 2 values");
    if (!(confidence > 0.0 && confidence < 1.0)) {
        fail(ROVER_E_INVALID_ARGUMENT, "confidence = " + format_double(confidence) + " must lie in (0, 1)");
    }
    const double na = static_cast<double>(a.episodes), nb = static_cast<double>(b.episodes);
    const double va = a.sd * a.sd, vb = b.sd * b.sd;
    double se, df;
    if (welch) {
        const double qa = va / na, qb = vb / nb;
        se = std::sqrt(qa + qb);
        df = (qa + qb) * (qa + qb) / (qa * qa / (na - 1.0) + qb * qb / (nb - 1.0));
    } else {
        df = na + nb - 2.0;
        const double pooled = ((na - 1.0) * va + (nb - 1.0) * vb) / df;
        se = std::sqrt(pooled * (1.0 / na + 1.0 / nb));
    }
    // Zero variances first: Welch's df is then 0 / 0, which is not an overflow.
    if (se == 0.0) {
        fail(ROVER_E_INVALID_ARGUMENT, "both samples have zero variance: the t statistic is undefined");
    }
    if (!std::isfinite(se) || !std::isfinite(df)) {
        fail(ROVER_E_INVALID_ARGUMENT, "the samples' variances overflow a double: the t statistic cannot be computed");
    }
    if (!(se > 0.0)) {
        fail(ROVER_E_INVALID_ARGUMENT, "the standard error is not positive: the t statistic is undefined");
    }
    TTest r{};
    r.a = a;
    r.b = b;
    r.difference = a.mean - b.mean;
    r.t = r.difference / se;
    r.df = df;
    r.p_value = t_two_sided_p(r.t, df);
    const double h = t_quantile(0.5 + confidence / 2.0, df) * se;
    r.ci_low = r.difference - h;
    r.ci_high = r.difference + h;
    r.confidence = confidence;
    return r;
}

TTest paired_ttest(const PairedSummary &s, double confidence) {
    const Summary &d = s.difference;
    if (d.episodes < 2) fail(ROVER_E_INVALID_ARGUMENT, "a paired test needs at least 2 pairs");
    if (!(confidence > 0.0 && confidence < 1.0)) {
        fail(ROVER_E_INVALID_ARGUMENT, "confidence = " + format_double(confidence) + " must lie in (0, 1)");
    }
    if (!std::isfinite(d.mean) || !std::isfinite(d.sd)) {
        fail(ROVER_E_INVALID_ARGUMENT, "the differences' variance overflows a double: the t statistic cannot be computed");
    }
    if (!(d.se > 0.0)) {
        fail(ROVER_E_INVALID_ARGUMENT, "every paired difference is the same: the t statistic is undefined");
    }
    const double df = static_cast<double>(d.episodes) - 1.0;
    TTest r{};
    r.a = s.a;
    r.b = s.b;
    r.difference = d.mean;
    r.t = d.mean / d.se;
    r.df = df;
    r.p_value = t_two_sided_p(r.t, df);
    const double h = t_quantile(0.5 + confidence / 2.0, df) * d.se;
    r.ci_low = d.mean - h;
    r.ci_high = d.mean + h;
    r.confidence = confidence;
    return r;
}

}  // namespace rover
