/*
 * The defaults reproduce the paper (label "statistical").
 *
 * Bernstein, Zilberstein, Washington & Bresina (2001), Table 2: expected
 * reward and standard deviation of the threshold policies 0..9, estimated
 * in the paper from 500 episodes each. With the DEFAULT model, each
 * threshold is evaluated here on 100,000 episodes and must match:
 *   mean within 3.0 + 4 se of the paper's value (3.0 covers the paper's
 *        own sampling error: sd / sqrt(500) is about 1.3);
 *   sd   within 4.0 + 4 se(sd) of the paper's value, se(sd) estimated from
 *        the sample's fourth moment, sqrt((m4 - s^4) / (4 s^2 n));
 *   and the best threshold is 3 or 4 (the paper finds 3, with 4 within 0.3).
 */
#include "test_common.h"

#define EPISODES 100000
#define SEED 20010101ULL

static const double PAPER_MEAN[10] = {132.8, 138.5, 143.3, 144.8, 144.5, 141.7, 130.4, 116.0, 99.8, 63.7};
static const double PAPER_SD[10] = {31.8, 27.1, 29.0, 29.1, 26.2, 27.2, 27.3, 27.3, 29.1, 33.4};

typedef struct row {
    rover_summary s;
    double se_sd;
    int status;
} row;

static row g_rows[10];

static int evaluate_all(void **state) {
    (void)state;
    rover_model *m = NULL;
    if (rover_model_create(&m) != ROVER_OK) return -1;
    double *ret = malloc(EPISODES * sizeof *ret);
    if (!ret) return -1;
    for (int k = 0; k < 10; ++k) {
        rover_policy *p = NULL;
        g_rows[k].status = rover_policy_create_threshold(&p, k);
        if (g_rows[k].status == ROVER_OK) {
            g_rows[k].status = rover_evaluate(m, p, EPISODES, SEED, 0, &g_rows[k].s, ret, EPISODES);
        }
        rover_policy_destroy(p);
        if (g_rows[k].status != ROVER_OK) continue;
        double mean = g_rows[k].s.mean, s2 = 0, m4 = 0;
        for (size_t i = 0; i < EPISODES; ++i) {
            double d = ret[i] - mean;
            s2 += d * d;
            m4 += d * d * d * d;
        }
        s2 /= EPISODES;
        m4 /= EPISODES;
        g_rows[k].se_sd = s2 > 0 ? sqrt(fmax(m4 - s2 * s2, 0.0) / (4.0 * s2 * EPISODES)) : 0.0;
    }
    free(ret);
    rover_model_destroy(m);
    print_message("threshold   mean (paper)          sd (paper)\n");
    for (int k = 0; k < 10; ++k) {
        print_message("%5d   %7.2f (%5.1f) +- %4.2f   %5.2f (%4.1f) +- %4.2f\n", k, g_rows[k].s.mean, PAPER_MEAN[k],
                      g_rows[k].s.se, g_rows[k].s.sd, PAPER_SD[k], g_rows[k].se_sd);
    }
    return 0;
}

static void check_threshold(int k) {
    const row *r = &g_rows[k];
    EXPECT_STATUS(r->status, ROVER_OK);
    assert_int_equal(r->s.episodes, EPISODES);
    double mean_tol = 3.0 + 4.0 * r->s.se;
    double sd_tol = 4.0 + 4.0 * r->se_sd;
    int ok = 1;
    if (!(fabs(r->s.mean - PAPER_MEAN[k]) <= mean_tol)) {
        print_error("threshold %d: mean %.3f, paper %.1f, tolerance %.3f\n", k, r->s.mean, PAPER_MEAN[k], mean_tol);
        ok = 0;
    }
    if (!(fabs(r->s.sd - PAPER_SD[k]) <= sd_tol)) {
        print_error("threshold %d: sd %.3f, paper %.1f, tolerance %.3f\n", k, r->s.sd, PAPER_SD[k], sd_tol);
        ok = 0;
    }
    if (!ok) fail();
}

#define THRESHOLD_TEST(k) \
    static void threshold_##k(void **state) { (void)state; check_threshold(k); }
THRESHOLD_TEST(0)
THRESHOLD_TEST(1)
THRESHOLD_TEST(2)
THRESHOLD_TEST(3)
THRESHOLD_TEST(4)
THRESHOLD_TEST(5)
THRESHOLD_TEST(6)
THRESHOLD_TEST(7)
THRESHOLD_TEST(8)
THRESHOLD_TEST(9)

static void best_threshold_is_3_or_4(void **state) {
    (void)state;
    int best = 0;
    for (int k = 0; k < 10; ++k) {
        EXPECT_STATUS(g_rows[k].status, ROVER_OK);
        if (g_rows[k].s.mean > g_rows[best].s.mean) best = k;
    }
    if (best != 3 && best != 4) {
        print_error("the best threshold is %d (mean %.3f); the paper's is 3 (4 within 0.3)\n", best,
                    g_rows[best].s.mean);
        fail();
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(threshold_0), cmocka_unit_test(threshold_1), cmocka_unit_test(threshold_2),
        cmocka_unit_test(threshold_3), cmocka_unit_test(threshold_4), cmocka_unit_test(threshold_5),
        cmocka_unit_test(threshold_6), cmocka_unit_test(threshold_7), cmocka_unit_test(threshold_8),
        cmocka_unit_test(threshold_9), cmocka_unit_test(best_threshold_is_3_or_4),
    };
    return cmocka_run_group_tests(tests, evaluate_all, NULL);
}
