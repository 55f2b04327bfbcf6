// C API: evaluation, summaries, t-tests and policy comparison.
#define ROVER_MDP_EXPERIMENTAL
#include <cmath>
#include <stdexcept>

#include "capi/capi.hpp"
#include "rover-mdp/progress.h"
#include "eval/evaluate.hpp"
#include "stats/ttest.hpp"

using namespace rover;
using namespace rover::capi;

namespace {

// Student, Welch or paired: the kinds of rover_compare_ext.
void check_any_ttest_kind(int kind) {
    if (kind != ROVER_TTEST_STUDENT && kind != ROVER_TTEST_WELCH && kind != ROVER_TTEST_PAIRED) {
        fail(ROVER_E_INVALID_ARGUMENT,
             "kind = " + std::to_string(kind) + " is not a rover_ttest_kind (0 Student, 1 Welch, 2 paired)");
    }
}

// Student or Welch, the tests of two independent samples: what the calls
// without common random numbers (rover_ttest, rover_compare) accept.
void check_independent_ttest_kind(int kind) {
    if (kind != ROVER_TTEST_STUDENT && kind != ROVER_TTEST_WELCH) {
        fail(ROVER_E_INVALID_ARGUMENT, "kind = " + std::to_string(kind) + " is not a rover_ttest_kind (0 Student, 1 Welch)");
    }
}

void to_c(const TTest &t, rover_ttest_result &out) {
    rover_ttest_result r{};
    capi::to_c(t.a, r.a);
    capi::to_c(t.b, r.b);
    r.difference = t.difference;
    r.t = t.t;
    r.df = t.df;
    r.p_value = t.p_value;
    r.ci_low = t.ci_low;
    r.ci_high = t.ci_high;
    r.confidence = t.confidence;
    out = r;
}

Summary summarize_array(const double *v, std::size_t n, const char *name) {
    require(v, name);
    Moments m;
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(v[i])) {
            fail(ROVER_E_INVALID_ARGUMENT, std::string(name) + "[" + std::to_string(i) + "] = " + format_double(v[i]) +
                                               " is not finite");
        }
        m.add(v[i]);
    }
    Summary s = summarize(m);
    if (!std::isfinite(s.mean) || !std::isfinite(s.sd)) {
        fail(ROVER_E_INVALID_ARGUMENT, std::string("the mean or variance of '") + name + "' overflows a double");
    }
    return s;
}

// Boost.Math reports an argument outside a distribution's domain by
// throwing std::domain_error (or overflow_error). Finite summaries reach it
// when a variance squared overflows (Welch's degrees of freedom become
// inf / inf = NaN): a bad argument, not a library bug.
TTest checked_ttest(const Summary &a, const Summary &b, bool welch, double confidence) {
    try {
        return ttest(a, b, welch, confidence);
    } catch (const std::domain_error &e) {
        fail(ROVER_E_INVALID_ARGUMENT, std::string("the samples' statistics are outside the t-test's domain: ") + e.what());
    } catch (const std::overflow_error &e) {
        fail(ROVER_E_INVALID_ARGUMENT, std::string("the samples' statistics overflow the t-test: ") + e.what());
    }
}


// The one body of rover_evaluate, rover_evaluate_ext and
// rover_evaluate_progress: the 1.0 entry point is the _ext one with its
// arguments as options.
void evaluate_with(const rover_model *model, const rover_policy *policy, uint64_t episodes,
                   const rover_evaluate_options &o, rover_summary *out, const EvalProgress *progress = nullptr) {
    const rover_model &m = require(model, "model");
    const Policy &p = require(policy, "policy").policy;
    require(out, "out");
    check_episodes(episodes);
    check_threads(o.threads);
    if (o.returns && o.returns_len < episodes) {
        fail(ROVER_E_INVALID_ARGUMENT, "returns_len = " + std::to_string(o.returns_len) +
                                           " is smaller than episodes = " + std::to_string(episodes));
    }
    if (o.first_episode > UINT64_MAX - episodes) {
        fail(ROVER_E_INVALID_ARGUMENT, "first_episode = " + std::to_string(o.first_episode) + " plus episodes = " +
                                           std::to_string(episodes) + " passes the last episode index 2^64 - 1");
    }
    capi::to_c(evaluate(m.model, p, episodes, o.seed, o.threads, o.returns, o.first_episode, progress), *out);
}

// The one body of rover_compare and rover_compare_ext; the 1.0 entry point
// predates the paired test and keeps refusing it.
void compare_with(const rover_model *model, const rover_policy *a, const rover_policy *b, uint64_t episodes,
                  const rover_compare_options &o, rover_ttest_result *out, bool paired_allowed) {
    const rover_model &m = require(model, "model");
    const Policy &pa = require(a, "a").policy;
    const Policy &pb = require(b, "b").policy;
    require(out, "out");
    check_episodes(episodes, 2);
    check_threads(o.threads);
    if (paired_allowed) {
        check_any_ttest_kind(o.kind);
    } else {
        check_independent_ttest_kind(o.kind);
    }
    if (!(o.confidence > 0.0 && o.confidence < 1.0)) {
        fail(ROVER_E_INVALID_ARGUMENT, "confidence = " + format_double(o.confidence) + " must lie in (0, 1)");
    }
    if (o.kind == ROVER_TTEST_PAIRED) {
        to_c(paired_ttest(evaluate_paired(m.model, pa, pb, episodes, o.seed, o.threads), o.confidence), *out);
        return;
    }
    Summary sa = evaluate(m.model, pa, episodes, o.seed, o.threads, nullptr);
    Summary sb = evaluate(m.model, pb, episodes, o.seed + 1, o.threads, nullptr);
    to_c(checked_ttest(sa, sb, o.kind == ROVER_TTEST_WELCH, o.confidence), *out);
}
// The options of an _ext call: the caller's, version-checked, or the defaults.
rover_evaluate_options evaluate_options(const rover_evaluate_options *opts) {
    rover_evaluate_options o = ROVER_EVALUATE_OPTIONS_INIT;
    if (opts) {
        check_struct_version(opts->version, ROVER_EVALUATE_OPTIONS_VERSION, "rover_evaluate_options");
        o = *opts;
    }
    return o;
}

}  // namespace

extern "C" {

int rover_evaluate(const rover_model *model, const rover_policy *policy, uint64_t episodes, uint64_t seed,
                   uint32_t threads, rover_summary *out, double *returns, size_t returns_len) {
    return guard(__func__, [&] {
        rover_evaluate_options o = ROVER_EVALUATE_OPTIONS_INIT;
        o.seed = seed;
        o.threads = threads;
        o.returns = returns;
        o.returns_len = returns_len;
        evaluate_with(model, policy, episodes, o, out);
    });
}

int rover_summarize(const double *values, size_t n, rover_summary *out) {
    return guard(__func__, [&] {
        require(out, "out");
        if (n == 0) fail(ROVER_E_INVALID_ARGUMENT, "n = 0: a summary needs at least one value");
        to_c(summarize_array(values, n, "values"), *out);
    });
}

int rover_ttest_summary(const rover_summary *a, const rover_summary *b, int kind, double confidence,
                        rover_ttest_result *out) {
    return guard(__func__, [&] {
        Summary sa = from_c(require(a, "a"), "a"), sb = from_c(require(b, "b"), "b");
        require(out, "out");
        check_independent_ttest_kind(kind);
        to_c(checked_ttest(sa, sb, kind == ROVER_TTEST_WELCH, confidence), *out);
    });
}

int rover_ttest(const double *a, size_t na, const double *b, size_t nb, int kind, double confidence,
                rover_ttest_result *out) {
    return guard(__func__, [&] {
        require(out, "out");
        check_independent_ttest_kind(kind);
        Summary sa = summarize_array(a, na, "a"), sb = summarize_array(b, nb, "b");
        to_c(checked_ttest(sa, sb, kind == ROVER_TTEST_WELCH, confidence), *out);
    });
}

int rover_mean_ci(const rover_summary *s, double confidence, double *low, double *high) {
    return guard(__func__, [&] {
        Summary x = from_c(require(s, "s"), "s");
        require(low, "low");
        require(high, "high");
        if (x.episodes < 2) fail(ROVER_E_INVALID_ARGUMENT, "the sample needs at least 2 values");
        if (!(confidence > 0.0 && confidence < 1.0)) {
            fail(ROVER_E_INVALID_ARGUMENT, "confidence = " + format_double(confidence) + " must lie in (0, 1)");
        }
        double se = x.sd / std::sqrt(static_cast<double>(x.episodes));
        double h = t_quantile(0.5 + confidence / 2.0, static_cast<double>(x.episodes - 1)) * se;
        *low = x.mean - h;
        *high = x.mean + h;
    });
}

int rover_t_two_sided_p(double t, double df, double *out) {
    return guard(__func__, [&] {
        require(out, "out");
        if (!std::isfinite(t)) fail(ROVER_E_INVALID_ARGUMENT, "t = " + format_double(t) + " is not finite");
        if (!(df > 0.0) || std::isnan(df)) fail(ROVER_E_INVALID_ARGUMENT, "df = " + format_double(df) + " must be > 0");
        *out = t_two_sided_p(t, df);
    });
}

int rover_compare(const rover_model *model, const rover_policy *a, const rover_policy *b, uint64_t episodes,
                  uint64_t seed, uint32_t threads, int kind, rover_ttest_result *out) {
    return guard(__func__, [&] {
        rover_compare_options o = ROVER_COMPARE_OPTIONS_INIT;
        o.kind = kind;
        o.seed = seed;
        o.threads = threads;
        compare_with(model, a, b, episodes, o, out, false);
    });
}

int rover_evaluate_options_init(rover_evaluate_options *opts, unsigned int version) {
    return guard(__func__, [&] {
        static const std::size_t sizes[] = {sizeof(rover_evaluate_options)};
        init_options(opts, version, rover_evaluate_options ROVER_EVALUATE_OPTIONS_INIT, sizes, "rover_evaluate_options");
    });
}

int rover_evaluate_ext(const rover_model *model, const rover_policy *policy, uint64_t episodes,
                       const rover_evaluate_options *opts, rover_summary *out) {
    return guard(__func__, [&] { evaluate_with(model, policy, episodes, evaluate_options(opts), out); });
}

int rover_evaluate_progress(const rover_model *model, const rover_policy *policy, uint64_t episodes,
                            const rover_evaluate_options *opts, rover_evaluate_progress_fn progress, void *user_data,
                            rover_summary *out) {
    return guard(__func__, [&] {
        const EvalProgress report = [&](std::uint64_t done, std::uint64_t total) {
            return progress(done, total, user_data) == 0;
        };
        evaluate_with(model, policy, episodes, evaluate_options(opts), out, progress ? &report : nullptr);
    });
}

int rover_compare_options_init(rover_compare_options *opts, unsigned int version) {
    return guard(__func__, [&] {
        static const std::size_t sizes[] = {sizeof(rover_compare_options)};
        init_options(opts, version, rover_compare_options ROVER_COMPARE_OPTIONS_INIT, sizes, "rover_compare_options");
    });
}

int rover_compare_ext(const rover_model *model, const rover_policy *a, const rover_policy *b, uint64_t episodes,
                      const rover_compare_options *opts, rover_ttest_result *out) {
    return guard(__func__, [&] {
        rover_compare_options o = ROVER_COMPARE_OPTIONS_INIT;
        if (opts) {
            check_struct_version(opts->version, ROVER_COMPARE_OPTIONS_VERSION, "rover_compare_options");
            o = *opts;
        }
        compare_with(model, a, b, episodes, o, out, true);
    });
}

}  // extern "C"
