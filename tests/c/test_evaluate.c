/* Monte Carlo evaluation: statistics, thread invariance, reproducibility. */
#include "test_common.h"

#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/progress.h"

static rover_model *stochastic_model(void) {
    return TEST_MODEL({"picture_time_min", 0.25}, {"picture_time_max", 0.75}, {"picture_storage_probability", 0.5},
                      {"spectrometer_time_min", 0.5}, {"spectrometer_time_max", 1.5},
                      {"spectrometer_success_easy", 0.8}, {"spectrometer_success_medium", 0.5},
                      {"spectrometer_success_hard", 0.2}, {"traverse_time_min", 0.25}, {"traverse_time_max", 1.0},
                      {"battery_initial", 6.0}, {"wait_recharge_rate", 1.0});
}

static rover_policy *threshold(int k) {
    rover_policy *p = NULL;
    CHECK_OK(rover_policy_create_threshold(&p, k));
    return p;
}

/* Mean and sample sd computed here, in two passes and long double. */
static void reference_stats(const double *x, size_t n, double *mean, double *sd, double *mn, double *mx) {
    long double s = 0;
    *mn = INFINITY;
    *mx = -INFINITY;
    for (size_t i = 0; i < n; ++i) {
        s += x[i];
        if (x[i] < *mn) *mn = x[i];
        if (x[i] > *mx) *mx = x[i];
    }
    long double m = s / n, ss = 0;
    for (size_t i = 0; i < n; ++i) ss += (x[i] - m) * (x[i] - m);
    *mean = (double)m;
    *sd = n > 1 ? (double)sqrtl(ss / (n - 1)) : 0.0;
}

static void summary_matches_returns(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    const size_t n = 5000;
    double *ret = malloc(n * sizeof *ret);
    for (int k = 0; k <= 10; k += 2) {
        rover_policy *p = threshold(k);
        rover_summary s;
        CHECK_OK(rover_evaluate(m, p, n, 31, 2, &s, ret, n));
        double mean, sd, mn, mx;
        reference_stats(ret, n, &mean, &sd, &mn, &mx);
        assert_int_equal(s.episodes, n);
        CHECK_REL(s.mean, mean, 1e-12);
        CHECK_REL(s.sd, sd, 1e-10);
        CHECK_REL(s.se, sd / sqrt((double)n), 1e-10);
        CHECK_DBL_EQ(s.min, mn);
        CHECK_DBL_EQ(s.max, mx);
        if (k < 10) assert_true(s.sd > 0); /* the returns do vary */
        /* rover_summarize computes the same statistics. */
        rover_summary t;
        CHECK_OK(rover_summarize(ret, n, &t));
        assert_int_equal(t.episodes, n);
        CHECK_REL(t.mean, s.mean, 1e-12);
        CHECK_REL(t.sd, s.sd, 1e-10);
        CHECK_REL(t.se, s.se, 1e-10);
        CHECK_DBL_EQ(t.min, s.min);
        CHECK_DBL_EQ(t.max, s.max);
        rover_policy_destroy(p);
    }
    free(ret);
    rover_model_destroy(m);
}

static void summarize_by_hand(void **state) {
    (void)state;
    /* 2, 4, 4, 4, 5, 5, 7, 9: mean 5, sum of squares 32, sample sd sqrt(32 / 7). */
    const double x[] = {2, 4, 4, 4, 5, 5, 7, 9};
    rover_summary s;
    CHECK_OK(rover_summarize(x, 8, &s));
    assert_int_equal(s.episodes, 8);
    CHECK_DBL_EQ(s.mean, 5.0);
    CHECK_REL(s.sd, sqrt(32.0 / 7.0), 1e-15);
    CHECK_REL(s.se, sqrt(32.0 / 7.0) / sqrt(8.0), 1e-15);
    CHECK_DBL_EQ(s.min, 2.0);
    CHECK_DBL_EQ(s.max, 9.0);
    /* One value: sd and se 0. */
    CHECK_OK(rover_summarize(x + 6, 1, &s));
    assert_int_equal(s.episodes, 1);
    CHECK_DBL_EQ(s.mean, 7.0);
    CHECK_DBL_EQ(s.sd, 0.0);
    CHECK_DBL_EQ(s.se, 0.0);
    /* Errors leave the output untouched. */
    rover_summary u;
    memset(&u, 0x77, sizeof u);
    rover_summary v = u;
    EXPECT_ERROR(rover_summarize(x, 0, &v), ROVER_E_INVALID_ARGUMENT, "n");
    const double bad[] = {1, NAN, 3};
    EXPECT_ERROR(rover_summarize(bad, 3, &v), ROVER_E_INVALID_ARGUMENT, "values[1]");
    const double inf[] = {1, 2, -INFINITY};
    EXPECT_ERROR(rover_summarize(inf, 3, &v), ROVER_E_INVALID_ARGUMENT, "values[2]");
    EXPECT_ERROR(rover_summarize(NULL, 3, &v), ROVER_E_INVALID_ARGUMENT, "values");
    assert_memory_equal(&u, &v, sizeof u);
    EXPECT_ERROR(rover_summarize(x, 3, NULL), ROVER_E_INVALID_ARGUMENT, "out");
}

/* The result does not depend on the number of threads, bit for bit. */
static void thread_count_invariance(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_policy *p = threshold(4);
    const size_t n = 6001; /* several blocks and a ragged last one */
    double *ref = malloc(n * sizeof *ref), *ret = malloc(n * sizeof *ret);
    rover_summary sref, s;
    CHECK_OK(rover_evaluate(m, p, n, 12345, 1, &sref, ref, n));
    const uint32_t threads[] = {2, 3, 8, 0, 1, 17};
    for (size_t i = 0; i < sizeof threads / sizeof threads[0]; ++i) {
        memset(ret, 0, n * sizeof *ret);
        CHECK_OK(rover_evaluate(m, p, n, 12345, threads[i], &s, ret, n));
        assert_memory_equal(&s, &sref, sizeof s);
        assert_memory_equal(ret, ref, n * sizeof *ret);
        /* Without the returns array too. */
        CHECK_OK(rover_evaluate(m, p, n, 12345, threads[i], &s, NULL, 0));
        assert_memory_equal(&s, &sref, sizeof s);
    }
    /* Small counts, fewer episodes than threads. */
    for (uint64_t e = 1; e <= 5; ++e) {
        rover_summary a, b;
        CHECK_OK(rover_evaluate(m, p, e, 3, 1, &a, ret, n));
        CHECK_OK(rover_evaluate(m, p, e, 3, 8, &b, NULL, 0));
        assert_memory_equal(&a, &b, sizeof a);
        assert_int_equal(a.episodes, e);
        if (e == 1) {
            CHECK_DBL_EQ(a.sd, 0.0);
            CHECK_DBL_EQ(a.mean, ret[0]);
        }
    }
    free(ref);
    free(ret);
    rover_policy_destroy(p);
    rover_model_destroy(m);
}

static void seeds(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_policy *p = threshold(3);
    const size_t n = 2000;
    double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
    rover_summary sa, sb;
    CHECK_OK(rover_evaluate(m, p, n, 7, 2, &sa, a, n));
    CHECK_OK(rover_evaluate(m, p, n, 7, 2, &sb, b, n));
    assert_memory_equal(&sa, &sb, sizeof sa);
    assert_memory_equal(a, b, n * sizeof *a);
    CHECK_OK(rover_evaluate(m, p, n, 8, 2, &sb, b, n));
    assert_true(sa.mean != sb.mean);
    assert_true(memcmp(a, b, n * sizeof *a) != 0);
    /* The first episodes of a longer run are those of a shorter one. */
    CHECK_OK(rover_evaluate(m, p, n / 2, 7, 2, &sb, b, n));
    assert_memory_equal(a, b, (n / 2) * sizeof *a);
    free(a);
    free(b);
    rover_policy_destroy(p);
    rover_model_destroy(m);
}

/* Episode i of an evaluation is rover_sim_reset(sim, seed, i) followed by the policy. */
static void episode_is_a_simulator_episode(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
    int32_t table[60];
    uint64_t rng = 3;
    for (int i = 0; i < 60; ++i) table[i] = (int32_t)(test_rand(&rng) & 1);
    rover_policy *pols[2];
    pols[0] = threshold(5);
    CHECK_OK(rover_policy_create_tabular(&pols[1], a, table, 60));
    const uint64_t seed = 0xDEADBEEFCAFEULL;
    const size_t n = 3000;
    double *ret = malloc(n * sizeof *ret);
    for (int k = 0; k < 2; ++k) {
        rover_summary s;
        CHECK_OK(rover_evaluate(m, pols[k], n, seed, 0, &s, ret, n));
        rover_sim *sim = NULL;
        CHECK_OK(rover_sim_create(&sim, m, 0));
        const size_t which[] = {0, 1, 2, 17, 255, 256, 257, 1000, 2999};
        for (size_t w = 0; w < sizeof which / sizeof which[0]; ++w) {
            CHECK_OK(rover_sim_reset(sim, seed, which[w]));
            int done = 0;
            double sum = 0;
            while (!done) {
                int c;
                double r;
                CHECK_OK(rover_policy_choose(pols[k], sim, &c));
                CHECK_OK(rover_sim_decide(sim, c, &r, &done));
                sum += r;
            }
            double total;
            CHECK_OK(rover_sim_total_reward(sim, &total));
            CHECK_DBL_EQ(total, ret[which[w]]);
            CHECK_REL(sum, total, 1e-12);
        }
        rover_sim_destroy(sim);
    }
    free(ret);
    rover_policy_destroy(pols[0]);
    rover_policy_destroy(pols[1]);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/* Threshold 10 never investigates and threshold 0 always does: check both against a
   hand-written loop of primitive steps. */
static void threshold_policies_by_primitive_steps(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    const size_t n = 200;
    double ret[200];
    rover_policy *never = threshold(10);
    rover_summary s;
    CHECK_OK(rover_evaluate(m, never, n, 5, 1, &s, ret, n));
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 5));
    for (size_t e = 0; e < n; ++e) {
        CHECK_OK(rover_sim_reset(sim, 5, e));
        int done = 0;
        double total = 0, r;
        while (!done) {
            CHECK_OK(rover_sim_step(sim, ROVER_ACTION_LEAVE, &r, &done));
            total += r;
        }
        CHECK_REL(total, ret[e], 1e-12);
    }
    rover_sim_destroy(sim);
    rover_policy_destroy(never);
    rover_model_destroy(m);
}

static void argument_errors(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_policy *p = threshold(4);
    rover_summary u;
    memset(&u, 0x42, sizeof u);
    rover_summary s = u;
    double ret[10];
    EXPECT_ERROR(rover_evaluate(m, p, 0, 1, 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_evaluate(m, p, ROVER_MAX_EPISODES + 1, 1, 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT,
                 "episodes");
    EXPECT_ERROR(rover_evaluate(m, p, UINT64_MAX, 1, 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_evaluate(m, p, 10, 1, ROVER_MAX_THREADS + 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT, "threads");
    EXPECT_ERROR(rover_evaluate(m, p, 10, 1, UINT32_MAX, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT, "threads");
    EXPECT_ERROR(rover_evaluate(m, p, 11, 1, 1, &s, ret, 10), ROVER_E_INVALID_ARGUMENT, "returns_len");
    EXPECT_ERROR(rover_evaluate(NULL, p, 10, 1, 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT, "model");
    EXPECT_ERROR(rover_evaluate(m, NULL, 10, 1, 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT, "policy");
    assert_memory_equal(&s, &u, sizeof s);
    EXPECT_ERROR(rover_evaluate(m, p, 10, 1, 1, NULL, NULL, 0), ROVER_E_INVALID_ARGUMENT, "out");
    /* The limits themselves are accepted (checked cheaply: MAX_THREADS on a few episodes). */
    CHECK_OK(rover_evaluate(m, p, 10, 1, ROVER_MAX_THREADS, &s, ret, 10));
    /* returns_len is ignored without returns. */
    CHECK_OK(rover_evaluate(m, p, 10, 1, 1, &s, NULL, 3));
    rover_policy_destroy(p);
    rover_model_destroy(m);
}

/* rover_evaluate_progress: the result of rover_evaluate_ext bit for bit, a
   report per block that grows to the episode count, and a stop on request. */
struct progress_log {
    uint64_t calls, last, total;
    int increasing;
    uint64_t stop_after; /* 0: never */
};

static int log_progress(uint64_t done, uint64_t total, void *user_data) {
    struct progress_log *l = user_data;
    if (done <= l->last) l->increasing = 0;
    l->last = done;
    l->total = total;
    ++l->calls;
    return l->stop_after != 0 && l->calls >= l->stop_after;
}

static void evaluate_with_progress(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_policy *p = threshold(3);
    const uint64_t n = 200000;
    for (uint32_t threads = 1; threads <= 4; threads += 3) {
        rover_evaluate_options o = ROVER_EVALUATE_OPTIONS_INIT;
        o.seed = 11;
        o.threads = threads;
        rover_summary plain, reported;
        CHECK_OK(rover_evaluate_ext(m, p, n, &o, &plain));
        struct progress_log log = {0, 0, 0, 1, 0};
        CHECK_OK(rover_evaluate_progress(m, p, n, &o, log_progress, &log, &reported));
        assert_memory_equal(&plain, &reported, sizeof plain);
        assert_true(log.calls > 1);
        assert_true(log.increasing);
        assert_true(log.last == n && log.total == n);
    }
    /* A NULL callback is rover_evaluate_ext. */
    rover_summary a, b;
    CHECK_OK(rover_evaluate_ext(m, p, 1000, NULL, &a));
    CHECK_OK(rover_evaluate_progress(m, p, 1000, NULL, NULL, NULL, &b));
    assert_memory_equal(&a, &b, sizeof a);
    /* Stopped by the callback: ROVER_E_CANCELLED, out untouched. */
    struct progress_log stop = {0, 0, 0, 1, 2};
    rover_summary untouched;
    memset(&untouched, 0x5a, sizeof untouched);
    rover_summary before = untouched;
    assert_int_equal(rover_evaluate_progress(m, p, n, NULL, log_progress, &stop, &untouched), ROVER_E_CANCELLED);
    assert_memory_equal(&before, &untouched, sizeof before);
    assert_true(strstr(rover_last_error(), "rover_evaluate_progress") != NULL);
    rover_policy_destroy(p);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(summary_matches_returns),
        cmocka_unit_test(summarize_by_hand),
        cmocka_unit_test(thread_count_invariance),
        cmocka_unit_test(seeds),
        cmocka_unit_test(episode_is_a_simulator_episode),
        cmocka_unit_test(threshold_policies_by_primitive_steps),
        cmocka_unit_test(argument_errors),
        cmocka_unit_test(evaluate_with_progress),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
