/*
 * t-tests and confidence intervals.
 *
 * Reference values come from two independent sources:
 *  - closed forms of the t distribution computed here: df = 1 (Cauchy),
 *    P(|T| >= t) = 1 - 2 atan(|t|) / pi, quantile tan(pi (q - 1/2));
 *    df = 2, P(|T| >= t) = 1 - |t| / sqrt(2 + t^2), quantile
 *    (2q - 1) / sqrt(2 q (1 - q));
 *  - SciPy 1.10.1 (Debian 12 python3-scipy), computed offline with
 *    scipy.stats.ttest_ind(A, B, equal_var=True/False), scipy.stats.t.ppf and
 *    2 * scipy.stats.t.sf(|t|, df); the numbers are embedded below.
 */
#include "test_common.h"

static double p_df1(double t) { return 1.0 - 2.0 * atan(fabs(t)) / TEST_PI; }
static double p_df2(double t) { return 1.0 - fabs(t) / sqrt(2.0 + t * t); }
static double q_df1(double q) { return tan(TEST_PI * (q - 0.5)); }
static double q_df2(double q) { return (2.0 * q - 1.0) / sqrt(2.0 * q * (1.0 - q)); }

static double two_sided_p(double t, double df) {
    double p = NAN;
    CHECK_OK(rover_t_two_sided_p(t, df, &p));
    return p;
}

static void closed_form_p_values(void **state) {
    (void)state;
    const double ts[] = {0.0, 0.1, 0.5, 1.0, 1.5, 2.0, 3.0, 6.3137515, 10.0, 100.0, -0.7, -4.0};
    for (size_t i = 0; i < sizeof ts / sizeof ts[0]; ++i) {
        CHECK_RELATIVE(two_sided_p(ts[i], 1.0), p_df1(ts[i]), 1e-9);
        CHECK_RELATIVE(two_sided_p(ts[i], 2.0), p_df2(ts[i]), 1e-9);
        /* Symmetric in the sign of t. */
        CHECK_DBL_EQ(two_sided_p(ts[i], 3.7), two_sided_p(-ts[i], 3.7));
    }
    CHECK_DBL_EQ(two_sided_p(0.0, 5.0), 1.0);
    /* Known critical values: t = 12.7062 (df 1) and 4.3027 (df 2) at p = 0.05. */
    CHECK_NEAR(two_sided_p(q_df1(0.975), 1.0), 0.05, 1e-12);
    CHECK_NEAR(two_sided_p(q_df2(0.975), 2.0), 0.05, 1e-12);
    CHECK_NEAR(q_df1(0.975), 12.7062, 1e-4);
    CHECK_NEAR(q_df2(0.975), 4.3027, 1e-4);
}

static void scipy_p_values(void **state) {
    (void)state;
    /* 2 * scipy.stats.t.sf(|t|, df), SciPy 1.10.1. */
    const struct {
        double t, df, p;
    } ref[] = {
        {2.0, 10, 0.07338803477074039},     {0.5, 3.5, 0.646850439322551},
        {-3.2, 25, 0.0037159684339301215},  {1.96, 1e6, 0.04999606758526978},
        {0.0, 7, 1.0},                      {12.0, 3, 0.001245015800789336},
        {-0.1, 0.5, 0.9463316211286064},    {4.0, 150, 9.915585939286198e-05},
    };
    for (size_t i = 0; i < sizeof ref / sizeof ref[0]; ++i) CHECK_RELATIVE(two_sided_p(ref[i].t, ref[i].df), ref[i].p, 1e-9);
    /* Monotone: a larger |t| has a smaller p. */
    double prev = 1.0;
    for (double t = 0.25; t < 8; t += 0.25) {
        double p = two_sided_p(t, 6.0);
        assert_true(p < prev && p > 0);
        prev = p;
    }
}

static void p_value_errors(void **state) {
    (void)state;
    double p = 42.0;
    EXPECT_ERROR(rover_t_two_sided_p(1.0, 0.0, &p), ROVER_E_INVALID_ARGUMENT, "df");
    EXPECT_ERROR(rover_t_two_sided_p(1.0, -1.0, &p), ROVER_E_INVALID_ARGUMENT, "df");
    EXPECT_ERROR(rover_t_two_sided_p(1.0, NAN, &p), ROVER_E_INVALID_ARGUMENT, "df");
    EXPECT_ERROR(rover_t_two_sided_p(NAN, 3.0, &p), ROVER_E_INVALID_ARGUMENT, "t");
    EXPECT_ERROR(rover_t_two_sided_p(INFINITY, 3.0, &p), ROVER_E_INVALID_ARGUMENT, "t");
    EXPECT_ERROR(rover_t_two_sided_p(1.0, 3.0, NULL), ROVER_E_INVALID_ARGUMENT, "out");
    CHECK_DBL_EQ(p, 42.0);
}

static rover_ttest_result ttest(const double *a, size_t na, const double *b, size_t nb, int kind, double conf) {
    rover_ttest_result r;
    memset(&r, 0, sizeof r);
    CHECK_OK(rover_ttest(a, na, b, nb, kind, conf, &r));
    return r;
}

/* Two pairs of two values: df = 2, everything in closed form. */
static void closed_form_tests(void **state) {
    (void)state;
    /* Student: a = {1, 3}, b = {4, 8}: variances 2 and 8, pooled 5, se = sqrt(5 (1/2 + 1/2)). */
    const double a[] = {1, 3}, b[] = {4, 8};
    rover_ttest_result r = ttest(a, 2, b, 2, ROVER_TTEST_STUDENT, 0.95);
    double se = sqrt(5.0), t = (2.0 - 6.0) / se;
    CHECK_DBL_EQ(r.difference, -4.0);
    CHECK_REL(r.t, t, 1e-14);
    CHECK_DBL_EQ(r.df, 2.0);
    CHECK_REL(r.p_value, p_df2(t), 1e-12);
    CHECK_REL(r.ci_low, -4.0 - q_df2(0.975) * se, 1e-12);
    CHECK_REL(r.ci_high, -4.0 + q_df2(0.975) * se, 1e-12);
    CHECK_DBL_EQ(r.confidence, 0.95);
    CHECK_DBL_EQ(r.a.mean, 2.0);
    CHECK_DBL_EQ(r.b.mean, 6.0);
    CHECK_REL(r.a.sd, sqrt(2.0), 1e-15);
    CHECK_REL(r.b.sd, sqrt(8.0), 1e-15);
    assert_int_equal(r.a.episodes, 2);
    assert_int_equal(r.b.episodes, 2);
    /* Welch with equal variances and sizes: df = 2 too. a = {1, 3}, b = {5, 7}. */
    const double c[] = {5, 7};
    r = ttest(a, 2, c, 2, ROVER_TTEST_WELCH, 0.9);
    se = sqrt(2.0 / 2 + 2.0 / 2);
    t = -4.0 / se;
    CHECK_REL(r.df, 2.0, 1e-14);
    CHECK_REL(r.t, t, 1e-14);
    CHECK_REL(r.p_value, p_df2(t), 1e-12);
    CHECK_REL(r.ci_low, -4.0 - q_df2(0.95) * se, 1e-12);
    CHECK_REL(r.ci_high, -4.0 + q_df2(0.95) * se, 1e-12);
    CHECK_DBL_EQ(r.confidence, 0.9);
    /* Welch with unequal variances: df = (qa + qb)^2 / (qa^2 / (na - 1) + qb^2 / (nb - 1)). */
    r = ttest(a, 2, b, 2, ROVER_TTEST_WELCH, 0.95);
    double qa = 2.0 / 2, qb = 8.0 / 2;
    CHECK_REL(r.df, (qa + qb) * (qa + qb) / (qa * qa + qb * qb), 1e-14);
    CHECK_REL(r.t, -4.0 / sqrt(qa + qb), 1e-14);
    /* Swapping the samples negates t and the interval. */
    rover_ttest_result s = ttest(b, 2, a, 2, ROVER_TTEST_WELCH, 0.95);
    CHECK_REL(s.t, -r.t, 1e-15);
    CHECK_REL(s.p_value, r.p_value, 1e-15);
    CHECK_REL(s.ci_low, -r.ci_high, 1e-12);
}

static void scipy_tests(void **state) {
    (void)state;
    const double A[] = {12.1, 14.3, 11.8, 15.2, 13.9, 12.7, 14.8};
    const double B[] = {10.2, 11.9, 13.1, 9.8, 12.4, 10.9};
    /* Reference: scipy.stats.ttest_ind and t.ppf (SciPy 1.10.1). */
    const struct {
        int kind;
        double conf, t, p, df, lo, hi;
    } ref[] = {
        {ROVER_TTEST_STUDENT, 0.95, 2.934559892639689, 0.013579221632915549, 11, 0.5398329422393733, 3.77921467680825},
        {ROVER_TTEST_STUDENT, 0.90, 2.934559892639689, 0.013579221632915549, 11, 0.8379436860851426, 3.4811039329624807},
        {ROVER_TTEST_WELCH, 0.95, 2.94388366859468, 0.013578709167590875, 10.815316704925893, 0.5415926383013119,
         3.7774549807463114},
        {ROVER_TTEST_WELCH, 0.90, 2.94388366859468, 0.013578709167590875, 10.815316704925893, 0.8400677405281836,
         3.4789798785194397},
    };
    for (size_t i = 0; i < sizeof ref / sizeof ref[0]; ++i) {
        rover_ttest_result r = ttest(A, 7, B, 6, ref[i].kind, ref[i].conf);
        CHECK_REL(r.t, ref[i].t, 1e-12);
        CHECK_RELATIVE(r.p_value, ref[i].p, 1e-9);
        CHECK_REL(r.df, ref[i].df, 1e-12);
        CHECK_REL(r.ci_low, ref[i].lo, 1e-10);
        CHECK_REL(r.ci_high, ref[i].hi, 1e-10);
        /* The same from the summaries. */
        rover_summary sa, sb;
        CHECK_OK(rover_summarize(A, 7, &sa));
        CHECK_OK(rover_summarize(B, 6, &sb));
        rover_ttest_result q;
        CHECK_OK(rover_ttest_summary(&sa, &sb, ref[i].kind, ref[i].conf, &q));
        assert_memory_equal(&q, &r, sizeof q);
    }
    /* Mean CI of A at 99%: t.ppf(0.995, 6) * sd / sqrt(7). */
    rover_summary sa;
    CHECK_OK(rover_summarize(A, 7, &sa));
    double lo = NAN, hi = NAN;
    CHECK_OK(rover_mean_ci(&sa, 0.99, &lo, &hi));
    CHECK_REL(lo, 11.657880995359067, 1e-10);
    CHECK_REL(hi, 15.427833290355222, 1e-10);
}

static void mean_ci_closed_form(void **state) {
    (void)state;
    /* n = 2: df 1. Values 3 and 5: mean 4, sd sqrt(2), se 1. */
    const double x[] = {3, 5};
    rover_summary s;
    CHECK_OK(rover_summarize(x, 2, &s));
    double lo, hi;
    CHECK_OK(rover_mean_ci(&s, 0.5, &lo, &hi));
    CHECK_REL(lo, 4.0 - q_df1(0.75), 1e-12); /* tan(pi / 4) = 1 */
    CHECK_REL(hi, 5.0, 1e-12);
    CHECK_OK(rover_mean_ci(&s, 0.95, &lo, &hi));
    CHECK_REL(hi - 4.0, q_df1(0.975), 1e-10);
    CHECK_REL(4.0 - lo, q_df1(0.975), 1e-10);
    /* n = 3: df 2. Values 1, 2, 6: mean 3, sd sqrt(7), se sqrt(7 / 3). */
    const double y[] = {1, 2, 6};
    CHECK_OK(rover_summarize(y, 3, &s));
    CHECK_OK(rover_mean_ci(&s, 0.8, &lo, &hi));
    CHECK_REL(hi - 3.0, q_df2(0.9) * sqrt(7.0 / 3.0), 1e-12);
    CHECK_REL(3.0 - lo, q_df2(0.9) * sqrt(7.0 / 3.0), 1e-12);
    /* A wider confidence gives a wider interval. */
    double lo2, hi2;
    CHECK_OK(rover_mean_ci(&s, 0.99, &lo2, &hi2));
    assert_true(lo2 < lo && hi2 > hi);
    /* Errors. */
    double u = 42, v = 43;
    EXPECT_ERROR(rover_mean_ci(&s, 0.0, &u, &v), ROVER_E_INVALID_ARGUMENT, "confidence");
    EXPECT_ERROR(rover_mean_ci(&s, 1.0, &u, &v), ROVER_E_INVALID_ARGUMENT, "confidence");
    EXPECT_ERROR(rover_mean_ci(&s, NAN, &u, &v), ROVER_E_INVALID_ARGUMENT, "confidence");
    EXPECT_ERROR(rover_mean_ci(NULL, 0.9, &u, &v), ROVER_E_INVALID_ARGUMENT, "'s'");
    EXPECT_ERROR(rover_mean_ci(&s, 0.9, NULL, &v), ROVER_E_INVALID_ARGUMENT, "low");
    EXPECT_ERROR(rover_mean_ci(&s, 0.9, &u, NULL), ROVER_E_INVALID_ARGUMENT, "high");
    rover_summary one;
    CHECK_OK(rover_summarize(y, 1, &one));
    EXPECT_ERROR(rover_mean_ci(&one, 0.9, &u, &v), ROVER_E_INVALID_ARGUMENT, "2");
    rover_summary bad = s;
    bad.mean = NAN;
    EXPECT_ERROR(rover_mean_ci(&bad, 0.9, &u, &v), ROVER_E_INVALID_ARGUMENT, "rover_mean_ci");
    bad = s;
    bad.sd = -1;
    EXPECT_ERROR(rover_mean_ci(&bad, 0.9, &u, &v), ROVER_E_INVALID_ARGUMENT, "sd");
    CHECK_DBL_EQ(u, 42);
    CHECK_DBL_EQ(v, 43);
}

static void ttest_errors(void **state) {
    (void)state;
    const double a[] = {1, 2, 3}, b[] = {2, 4, 7}, same[] = {5, 5, 5}, nan[] = {1, NAN, 3};
    rover_ttest_result u, r;
    memset(&u, 0x3C, sizeof u);
    r = u;
    EXPECT_ERROR(rover_ttest(a, 1, b, 3, ROVER_TTEST_STUDENT, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "2");
    EXPECT_ERROR(rover_ttest(a, 3, b, 1, ROVER_TTEST_WELCH, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "2");
    EXPECT_ERROR(rover_ttest(a, 0, b, 3, ROVER_TTEST_STUDENT, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "rover_ttest");
    EXPECT_ERROR(rover_ttest(a, 3, b, 3, 2, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "kind");
    EXPECT_ERROR(rover_ttest(a, 3, b, 3, -1, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "kind");
    EXPECT_ERROR(rover_ttest(a, 3, b, 3, ROVER_TTEST_STUDENT, 0.0, &r), ROVER_E_INVALID_ARGUMENT, "confidence");
    EXPECT_ERROR(rover_ttest(a, 3, b, 3, ROVER_TTEST_STUDENT, 1.0, &r), ROVER_E_INVALID_ARGUMENT, "confidence");
    EXPECT_ERROR(rover_ttest(a, 3, b, 3, ROVER_TTEST_STUDENT, NAN, &r), ROVER_E_INVALID_ARGUMENT, "confidence");
    EXPECT_ERROR(rover_ttest(same, 3, same, 3, ROVER_TTEST_STUDENT, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "variance");
    EXPECT_ERROR(rover_ttest(same, 3, same, 3, ROVER_TTEST_WELCH, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "variance");
    EXPECT_ERROR(rover_ttest(nan, 3, b, 3, ROVER_TTEST_STUDENT, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "a[1]");
    EXPECT_ERROR(rover_ttest(a, 3, nan, 3, ROVER_TTEST_STUDENT, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "b[1]");
    EXPECT_ERROR(rover_ttest(NULL, 3, b, 3, ROVER_TTEST_STUDENT, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "'a'");
    EXPECT_ERROR(rover_ttest(a, 3, NULL, 3, ROVER_TTEST_STUDENT, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "'b'");
    assert_memory_equal(&r, &u, sizeof r);
    EXPECT_ERROR(rover_ttest(a, 3, b, 3, ROVER_TTEST_STUDENT, 0.95, NULL), ROVER_E_INVALID_ARGUMENT, "out");
    /* One sample constant is fine. */
    CHECK_OK(rover_ttest(same, 3, b, 3, ROVER_TTEST_WELCH, 0.95, &r));
    CHECK_OK(rover_ttest(same, 3, b, 3, ROVER_TTEST_STUDENT, 0.95, &r));

    rover_summary sa, sb;
    CHECK_OK(rover_summarize(a, 3, &sa));
    CHECK_OK(rover_summarize(b, 3, &sb));
    r = u;
    rover_summary bad = sa;
    bad.episodes = 1;
    EXPECT_ERROR(rover_ttest_summary(&bad, &sb, ROVER_TTEST_STUDENT, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "2");
    bad = sa;
    bad.sd = NAN;
    EXPECT_ERROR(rover_ttest_summary(&bad, &sb, ROVER_TTEST_STUDENT, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "'a'");
    bad = sb;
    bad.mean = INFINITY;
    EXPECT_ERROR(rover_ttest_summary(&sa, &bad, ROVER_TTEST_STUDENT, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "'b'");
    EXPECT_ERROR(rover_ttest_summary(&sa, &sb, 7, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "kind");
    EXPECT_ERROR(rover_ttest_summary(&sa, &sb, ROVER_TTEST_WELCH, 1.5, &r), ROVER_E_INVALID_ARGUMENT, "confidence");
    EXPECT_ERROR(rover_ttest_summary(NULL, &sb, ROVER_TTEST_WELCH, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "'a'");
    EXPECT_ERROR(rover_ttest_summary(&sa, NULL, ROVER_TTEST_WELCH, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "'b'");
    assert_memory_equal(&r, &u, sizeof r);
}

static rover_model *stochastic_model(void) {
    return TEST_MODEL({"picture_time_min", 0.25}, {"picture_time_max", 0.75}, {"picture_storage_probability", 0.5},
                      {"spectrometer_time_min", 0.5}, {"spectrometer_time_max", 1.5},
                      {"spectrometer_success_easy", 0.8}, {"spectrometer_success_medium", 0.5},
                      {"spectrometer_success_hard", 0.2}, {"traverse_time_min", 0.25}, {"traverse_time_max", 1.0},
                      {"battery_initial", 6.0}, {"wait_recharge_rate", 1.0});
}

/* rover_compare = rover_evaluate(A, seed) and rover_evaluate(B, seed + 1), then the test. */
static void compare(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_policy *a = NULL, *b = NULL;
    CHECK_OK(rover_policy_create_threshold(&a, 3));
    CHECK_OK(rover_policy_create_threshold(&b, 7));
    const uint64_t n = 3000, seed = 1000;
    for (int kind = 0; kind <= 1; ++kind) {
        rover_ttest_result r;
        CHECK_OK(rover_compare(m, a, b, n, seed, 2, kind, &r));
        rover_summary sa, sb;
        CHECK_OK(rover_evaluate(m, a, n, seed, 1, &sa, NULL, 0));
        CHECK_OK(rover_evaluate(m, b, n, seed + 1, 1, &sb, NULL, 0));
        assert_memory_equal(&r.a, &sa, sizeof sa);
        assert_memory_equal(&r.b, &sb, sizeof sb);
        rover_ttest_result t;
        CHECK_OK(rover_ttest_summary(&sa, &sb, kind, 0.95, &t));
        assert_memory_equal(&r, &t, sizeof r);
        CHECK_DBL_EQ(r.confidence, 0.95);
        CHECK_DBL_EQ(r.difference, sa.mean - sb.mean);
        assert_true(r.ci_low < r.difference && r.difference < r.ci_high);
        /* Same result for any thread count. */
        rover_ttest_result r8;
        CHECK_OK(rover_compare(m, a, b, n, seed, 8, kind, &r8));
        assert_memory_equal(&r, &r8, sizeof r);
    }
    /* A policy against itself: B's episodes are other episodes, so the means differ. */
    rover_ttest_result self;
    CHECK_OK(rover_compare(m, a, a, n, seed, 1, ROVER_TTEST_WELCH, &self));
    assert_true(self.difference != 0.0);
    assert_true(self.a.mean != self.b.mean);
    /* Errors. */
    rover_ttest_result u, r;
    memset(&u, 0x11, sizeof u);
    r = u;
    EXPECT_ERROR(rover_compare(m, a, b, 1, seed, 1, 0, &r), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_compare(m, a, b, ROVER_MAX_EPISODES + 1, seed, 1, 0, &r), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_compare(m, a, b, 10, seed, ROVER_MAX_THREADS + 1, 0, &r), ROVER_E_INVALID_ARGUMENT, "threads");
    EXPECT_ERROR(rover_compare(m, a, b, 10, seed, 1, 2, &r), ROVER_E_INVALID_ARGUMENT, "kind");
    EXPECT_ERROR(rover_compare(NULL, a, b, 10, seed, 1, 0, &r), ROVER_E_INVALID_ARGUMENT, "model");
    EXPECT_ERROR(rover_compare(m, NULL, b, 10, seed, 1, 0, &r), ROVER_E_INVALID_ARGUMENT, "'a'");
    EXPECT_ERROR(rover_compare(m, a, NULL, 10, seed, 1, 0, &r), ROVER_E_INVALID_ARGUMENT, "'b'");
    assert_memory_equal(&r, &u, sizeof r);
    EXPECT_ERROR(rover_compare(m, a, b, 10, seed, 1, 0, NULL), ROVER_E_INVALID_ARGUMENT, "out");
    rover_policy_destroy(a);
    rover_policy_destroy(b);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(closed_form_p_values),
        cmocka_unit_test(scipy_p_values),
        cmocka_unit_test(p_value_errors),
        cmocka_unit_test(closed_form_tests),
        cmocka_unit_test(scipy_tests),
        cmocka_unit_test(mean_ci_closed_form),
        cmocka_unit_test(ttest_errors),
        cmocka_unit_test(compare),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
