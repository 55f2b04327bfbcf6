/*
 * First-visit Monte Carlo control, checked by hand on short deterministic
 * days built from the explicit test model (test_common.h).
 */
#include "test_common.h"

/*
 * One decision a day: day 10 h, a 20 h drive (it never arrives), no energy
 * costs. At the start site (importance 5, time bin 0: abstract state 5 with
 * 6 time bins):
 *   leave:       reward 5 * f00 = 2.5
 *   investigate: two pictures and a spectrometer run (2 h), then leave:
 *                reward 5 * f21 = 80.
 */
static rover_model *one_decision_model(void) {
    return TEST_MODEL({"day_length", 10.0}, {"traverse_time_min", 20.0}, {"traverse_time_max", 20.0},
                      {"traverse_energy_rate", 0.0}, {"picture_energy", 0.0}, {"spectrometer_energy", 0.0});
}
#define S0 5
#define R_LEAVE 2.5
#define R_INVESTIGATE 80.0

/*
 * Three decisions a day if the rover always investigates: day 12 h,
 * investigate 2 h, drive 2.5 h; decisions at 12 h, 7.5 h and 3 h left
 * (time bins 0, 2 and 4 of 6); the third drive (2.5 h with 1 h left) does
 * not fit. Rewards are importance * f21 = importance * 16. No energy is
 * used and storage is never used.
 */
static rover_model *three_decision_model(void) {
    return TEST_MODEL({"traverse_time_min", 2.5}, {"traverse_time_max", 2.5}, {"traverse_energy_rate", 0.0},
                      {"picture_energy", 0.0}, {"spectrometer_energy", 0.0}, {"picture_storage_probability", 0.0});
}

static rover_model *stochastic_model(void) {
    return TEST_MODEL({"picture_time_min", 0.25}, {"picture_time_max", 0.75}, {"picture_storage_probability", 0.5},
                      {"spectrometer_time_min", 0.5}, {"spectrometer_time_max", 1.5},
                      {"spectrometer_success_easy", 0.8}, {"spectrometer_success_medium", 0.5},
                      {"spectrometer_success_hard", 0.2}, {"traverse_time_min", 0.25}, {"traverse_time_max", 1.0},
                      {"battery_initial", 6.0}, {"wait_recharge_rate", 1.0});
}

static rover_abstraction *abstraction(const rover_model *m, uint32_t time_bins) {
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, time_bins, 1, 1, 1));
    return a;
}

static rover_learner *learner(const rover_model *m, const rover_abstraction *a, uint64_t seed, double alpha,
                              double epsilon, double initial_q) {
    rover_learner *l = (rover_learner *)&l;
    CHECK_OK(rover_learner_create(&l, m, a, seed));
    assert_true(l != (rover_learner *)&l);
    CHECK_OK(rover_learner_set(l, "alpha", alpha));
    CHECK_OK(rover_learner_set(l, "epsilon", epsilon));
    CHECK_OK(rover_learner_set(l, "initial_q", initial_q));
    return l;
}

static uint64_t episodes(const rover_learner *l) {
    uint64_t n = 999999;
    CHECK_OK(rover_learner_episodes(l, &n));
    return n;
}

/* Checks every Q value and visit count against the expected arrays. */
static void check_table(const rover_learner *l, const double *q_want, const uint64_t *v_want, size_t states) {
    double *q = malloc(2 * states * sizeof *q);
    uint64_t *v = malloc(2 * states * sizeof *v);
    CHECK_OK(rover_learner_q(l, q, 2 * states));
    CHECK_OK(rover_learner_visits(l, v, 2 * states));
    for (size_t i = 0; i < 2 * states; ++i) {
        if (q[i] != q_want[i] || v[i] != v_want[i]) {
            print_error("Q(%zu, %s) = %.17g (visits %llu), expected %.17g (visits %llu)\n", i / 2,
                        i % 2 ? "investigate" : "leave", q[i], (unsigned long long)v[i], q_want[i],
                        (unsigned long long)v_want[i]);
            fail();
        }
    }
    free(q);
    free(v);
}

static void fill(double *q, size_t n, double value) {
    for (size_t i = 0; i < n; ++i) q[i] = value;
}

/* Q(s, a) <- (1 - alpha) Q(s, a) + alpha G, on the first visit only; ties investigate. */
static void one_decision_update(void **state) {
    (void)state;
    rover_model *m = one_decision_model();
    rover_abstraction *a = abstraction(m, 6);
    rover_learner *l = learner(m, a, 1, 0.5, 0.0, 1.0);
    double q[120];
    uint64_t v[120] = {0};
    fill(q, 120, 1.0);
    check_table(l, q, v, 60);
    assert_int_equal(episodes(l), 0);

    /* Episode 1: Q(S0, .) tie at 1 -> investigate, G = 80. */
    CHECK_OK(rover_learner_run(l, 1));
    q[2 * S0 + ROVER_CHOICE_INVESTIGATE] = 0.5 * 1.0 + 0.5 * R_INVESTIGATE; /* 40.5 */
    v[2 * S0 + ROVER_CHOICE_INVESTIGATE] = 1;
    check_table(l, q, v, 60);
    assert_int_equal(episodes(l), 1);
    /* Episode 2: investigate is greedy (40.5 > 1). */
    CHECK_OK(rover_learner_run(l, 1));
    q[2 * S0 + ROVER_CHOICE_INVESTIGATE] = 0.5 * 40.5 + 0.5 * R_INVESTIGATE; /* 60.25 */
    v[2 * S0 + ROVER_CHOICE_INVESTIGATE] = 2;
    check_table(l, q, v, 60);

    /* Make leave greedy by hand: it is taken and updated. */
    q[2 * S0 + ROVER_CHOICE_LEAVE] = 100.0;
    CHECK_OK(rover_learner_set_q(l, q, 120));
    CHECK_OK(rover_learner_run(l, 1));
    q[2 * S0 + ROVER_CHOICE_LEAVE] = 0.5 * 100.0 + 0.5 * R_LEAVE;
    v[2 * S0 + ROVER_CHOICE_LEAVE] = 1;
    check_table(l, q, v, 60);
    assert_int_equal(episodes(l), 3);

    /* An exact tie, set by hand, goes to investigate. */
    q[2 * S0 + ROVER_CHOICE_LEAVE] = 3.0;
    q[2 * S0 + ROVER_CHOICE_INVESTIGATE] = 3.0;
    CHECK_OK(rover_learner_set_q(l, q, 120));
    CHECK_OK(rover_learner_run(l, 1));
    q[2 * S0 + ROVER_CHOICE_INVESTIGATE] = 0.5 * 3.0 + 0.5 * R_INVESTIGATE;
    v[2 * S0 + ROVER_CHOICE_INVESTIGATE] = 3;
    check_table(l, q, v, 60);

    /* The greedy policy breaks ties towards investigate too. */
    rover_policy *p = NULL;
    CHECK_OK(rover_learner_policy(l, &p));
    int32_t table[60];
    CHECK_OK(rover_policy_table(p, table, 60));
    for (int s = 0; s < 60; ++s) {
        int want = q[2 * s + 1] >= q[2 * s] ? ROVER_CHOICE_INVESTIGATE : ROVER_CHOICE_LEAVE;
        assert_int_equal(table[s], want);
    }
    assert_int_equal(table[S0], ROVER_CHOICE_INVESTIGATE);
    assert_int_equal(table[0], ROVER_CHOICE_INVESTIGATE); /* untouched tie at 1.0 */
    rover_policy_destroy(p);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/* epsilon = 1: the lower-valued choice every time. */
static void epsilon_one_takes_lower_value(void **state) {
    (void)state;
    rover_model *m = one_decision_model();
    rover_abstraction *a = abstraction(m, 6);
    rover_learner *l = learner(m, a, 2, 0.5, 1.0, 1.0);
    double q[120];
    uint64_t v[120] = {0};
    fill(q, 120, 1.0);
    const size_t L = 2 * S0 + ROVER_CHOICE_LEAVE, I = 2 * S0 + ROVER_CHOICE_INVESTIGATE;
    /* Tie: greedy investigates, so exploring leaves. */
    CHECK_OK(rover_learner_run(l, 1));
    q[L] = 0.5 * 1.0 + 0.5 * R_LEAVE; /* 1.75 > 1: leave is now greedy */
    v[L] = 1;
    check_table(l, q, v, 60);
    CHECK_OK(rover_learner_run(l, 1));
    q[I] = 0.5 * 1.0 + 0.5 * R_INVESTIGATE; /* 40.5: investigate greedy */
    v[I] = 1;
    check_table(l, q, v, 60);
    CHECK_OK(rover_learner_run(l, 1));
    q[L] = 0.5 * q[L] + 0.5 * R_LEAVE;
    v[L] = 2;
    check_table(l, q, v, 60);
    /* Investigate (40.5) is still greedy: leave again. */
    CHECK_OK(rover_learner_run(l, 1));
    q[L] = 0.5 * q[L] + 0.5 * R_LEAVE;
    v[L] = 3;
    check_table(l, q, v, 60);
    /* Make leave greedy by hand: investigate is taken. */
    q[L] = 50.0;
    CHECK_OK(rover_learner_set_q(l, q, 120));
    CHECK_OK(rover_learner_run(l, 1));
    q[I] = 0.5 * q[I] + 0.5 * R_INVESTIGATE;
    v[I] = 2;
    check_table(l, q, v, 60);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/* Exploration with probability epsilon, and none at epsilon 0. */
static void exploration_rate(void **state) {
    (void)state;
    rover_model *m = one_decision_model();
    rover_abstraction *a = abstraction(m, 6);
    double q[120];
    fill(q, 120, 0.0);
    for (int s = 0; s < 60; ++s) {
        q[2 * s + ROVER_CHOICE_LEAVE] = 1e6; /* greedy leave for the whole run */
        q[2 * s + ROVER_CHOICE_INVESTIGATE] = -1e6;
    }
    const double eps = 0.25;
    const int n = 4000;
    rover_learner *l = learner(m, a, 3, 0.001, eps, 0.0);
    CHECK_OK(rover_learner_set_q(l, q, 120));
    CHECK_OK(rover_learner_run(l, (uint64_t)n));
    uint64_t v[120];
    CHECK_OK(rover_learner_visits(l, v, 120));
    assert_int_equal(v[2 * S0] + v[2 * S0 + 1], n);
    CHECK_NEAR((double)v[2 * S0 + 1], n * eps, 5 * sqrt(n * eps * (1 - eps)));
    rover_learner_destroy(l);

    l = learner(m, a, 3, 0.001, 0.0, 0.0);
    CHECK_OK(rover_learner_set_q(l, q, 120));
    CHECK_OK(rover_learner_run(l, 500));
    CHECK_OK(rover_learner_visits(l, v, 120));
    assert_int_equal(v[2 * S0], 500);
    assert_int_equal(v[2 * S0 + 1], 0);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

typedef struct replay {
    int n;
    size_t states[16];
    double rewards[16];
} replay;

/* The day of (seed, 0) when the rover always investigates, replayed on a simulator. */
static replay replay_investigating(const rover_model *m, const rover_abstraction *a, uint64_t seed) {
    replay r;
    memset(&r, 0, sizeof r);
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, seed));
    CHECK_OK(rover_sim_reset(sim, seed, 0));
    int done = 0;
    while (!done) {
        assert_true(r.n < 16);
        CHECK_OK(rover_abstraction_index_sim(a, sim, &r.states[r.n]));
        double imp = test_obs_get(sim, ROVER_OBS_IMPORTANCE);
        CHECK_OK(rover_sim_decide(sim, ROVER_CHOICE_INVESTIGATE, &r.rewards[r.n], &done));
        CHECK_DBL_EQ(r.rewards[r.n], imp * 16.0); /* importance * f21 */
        r.n++;
    }
    rover_sim_destroy(sim);
    return r;
}

/* The return of each decision is the sum of the rewards from it to the end. */
static void returns_to_the_end(void **state) {
    (void)state;
    rover_model *m = three_decision_model();
    rover_abstraction *a = abstraction(m, 6);
    const uint64_t seed = 11;
    replay r = replay_investigating(m, a, seed);
    assert_int_equal(r.n, 3);
    /* Time bins 0, 2, 4; the first site is the start site. */
    assert_int_equal(r.states[0], S0);
    assert_int_equal(r.states[1] / 10, 2);
    assert_int_equal(r.states[2] / 10, 4);

    rover_learner *l = learner(m, a, seed, 0.5, 0.0, 1.0); /* all ties: always investigate */
    CHECK_OK(rover_learner_run(l, 1));
    double q[120];
    uint64_t v[120] = {0};
    fill(q, 120, 1.0);
    const double g3 = r.rewards[2], g2 = r.rewards[1] + g3, g1 = r.rewards[0] + g2;
    q[2 * r.states[0] + 1] = 0.5 * 1.0 + 0.5 * g1;
    q[2 * r.states[1] + 1] = 0.5 * 1.0 + 0.5 * g2;
    q[2 * r.states[2] + 1] = 0.5 * 1.0 + 0.5 * g3;
    v[2 * r.states[0] + 1] = v[2 * r.states[1] + 1] = v[2 * r.states[2] + 1] = 1;
    check_table(l, q, v, 60);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/* With one time bin the start site's state (importance 5) comes back when a later site
   has importance 5: only its first visit (return from the start) counts. */
static void later_visits_are_ignored(void **state) {
    (void)state;
    rover_model *m = three_decision_model();
    rover_abstraction *a = abstraction(m, 1);
    uint64_t seed = 0;
    replay r;
    int found = 0;
    for (seed = 1; seed < 2000 && !found; ++seed) {
        r = replay_investigating(m, a, seed);
        assert_int_equal(r.n, 3);
        found = r.states[1] == S0 || r.states[2] == S0;
    }
    assert_true(found);
    --seed;

    rover_learner *l = learner(m, a, seed, 0.5, 0.0, 1.0);
    CHECK_OK(rover_learner_run(l, 1));
    double q[20];
    uint64_t v[20] = {0};
    fill(q, 20, 1.0);
    double g[3];
    g[2] = r.rewards[2];
    g[1] = r.rewards[1] + g[2];
    g[0] = r.rewards[0] + g[1];
    for (int k = 2; k >= 0; --k) { /* backwards, so that the first visit is written last */
        q[2 * r.states[k] + 1] = 0.5 * 1.0 + 0.5 * g[k];
        v[2 * r.states[k] + 1] = 1;
    }
    /* The first visit's return differs from the later one's (reward 80 at the start). */
    assert_true(g[0] != g[r.states[1] == S0 ? 1 : 2]);
    check_table(l, q, v, 10);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void split_runs_equal_one_run(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = abstraction(m, 6);
    rover_learner *l1 = NULL, *l2 = NULL;
    CHECK_OK(rover_learner_create(&l1, m, a, 77));
    CHECK_OK(rover_learner_create(&l2, m, a, 77));
    CHECK_OK(rover_learner_run(l1, 500));
    CHECK_OK(rover_learner_run(l1, 500));
    CHECK_OK(rover_learner_run(l2, 1000));
    assert_int_equal(episodes(l1), 1000);
    assert_int_equal(episodes(l2), 1000);
    double q1[120], q2[120];
    uint64_t v1[120], v2[120];
    CHECK_OK(rover_learner_q(l1, q1, 120));
    CHECK_OK(rover_learner_q(l2, q2, 120));
    CHECK_OK(rover_learner_visits(l1, v1, 120));
    CHECK_OK(rover_learner_visits(l2, v2, 120));
    assert_memory_equal(q1, q2, sizeof q1);
    assert_memory_equal(v1, v2, sizeof v1);
    /* It did learn something, and both actions were tried. */
    uint64_t total[2] = {0, 0};
    for (int i = 0; i < 120; ++i) total[i % 2] += v1[i];
    assert_true(total[0] > 0 && total[1] > 0);
    /* Another seed learns differently. */
    rover_learner *l3 = NULL;
    CHECK_OK(rover_learner_create(&l3, m, a, 78));
    CHECK_OK(rover_learner_run(l3, 1000));
    double q3[120];
    CHECK_OK(rover_learner_q(l3, q3, 120));
    assert_true(memcmp(q1, q3, sizeof q1) != 0);
    rover_learner_destroy(l1);
    rover_learner_destroy(l2);
    rover_learner_destroy(l3);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

typedef struct progress_log {
    int calls;
    uint64_t done[64];
    uint64_t total[64];
    double mean[64];
    double eval[64];
    uint64_t stop_at;
    /* For checking eval_mean from inside the callback. */
    const rover_learner *learner;
    const rover_model *model;
    uint64_t seed;
    uint64_t eval_episodes;
    int eval_checked;
} progress_log;

static int progress(uint64_t done, uint64_t total, double mean_return, double eval_mean, void *user_data) {
    progress_log *p = user_data;
    if (p->calls < 64) {
        p->done[p->calls] = done;
        p->total[p->calls] = total;
        p->mean[p->calls] = mean_return;
        p->eval[p->calls] = eval_mean;
    }
    p->calls++;
    if (p->learner && p->eval_episodes) {
        /* The evaluation is of the current greedy policy on episodes (seed + 1, i), one thread. */
        rover_policy *g = NULL;
        rover_summary s;
        if (rover_learner_policy(p->learner, &g) == ROVER_OK &&
            rover_evaluate(p->model, g, p->eval_episodes, p->seed + 1, 1, &s, NULL, 0) == ROVER_OK &&
            s.mean == eval_mean) {
            p->eval_checked++;
        }
        rover_policy_destroy(g);
    }
    return p->stop_at != 0 && done == p->stop_at;
}

static void progress_reports(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = abstraction(m, 6);
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 5));
    progress_log log;
    memset(&log, 0, sizeof log);
    CHECK_OK(rover_learner_set_progress(l, progress, 100, 0, &log));
    CHECK_OK(rover_learner_run(l, 1000));
    assert_int_equal(log.calls, 10);
    for (int i = 0; i < 10; ++i) {
        assert_int_equal(log.done[i], 100 * (uint64_t)(i + 1));
        assert_int_equal(log.total[i], 1000);
        assert_true(isfinite(log.mean[i]));
        assert_true(isnan(log.eval[i])); /* no periodic evaluation asked for */
    }
    /* A second run: counts continue over all runs; each multiple of 100 is reported, and
       any other report is the end of the run. */
    memset(&log, 0, sizeof log);
    CHECK_OK(rover_learner_run(l, 250));
    assert_true(log.calls == 2 || log.calls == 3);
    assert_int_equal(log.done[0], 1100);
    assert_int_equal(log.done[1], 1200);
    if (log.calls == 3) assert_int_equal(log.done[2], 1250);
    for (int i = 0; i < log.calls; ++i) assert_int_equal(log.total[i], 1250);
    /* Without a callback nothing is reported. */
    memset(&log, 0, sizeof log);
    CHECK_OK(rover_learner_set_progress(l, NULL, 0, 0, NULL));
    CHECK_OK(rover_learner_run(l, 300));
    assert_int_equal(log.calls, 0);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void progress_cancel(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = abstraction(m, 6);
    rover_learner *l = NULL, *ref = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 9));
    CHECK_OK(rover_learner_create(&ref, m, a, 9));
    progress_log log;
    memset(&log, 0, sizeof log);
    log.stop_at = 300;
    CHECK_OK(rover_learner_set_progress(l, progress, 50, 0, &log));
    EXPECT_ERROR(rover_learner_run(l, 1000), ROVER_E_CANCELLED, "rover_learner_run");
    EXPECT_MESSAGE_HAS("300");
    assert_int_equal(log.calls, 6);
    assert_int_equal(episodes(l), 300);
    /* Q is that of 300 episodes. */
    CHECK_OK(rover_learner_run(ref, 300));
    double q1[120], q2[120];
    CHECK_OK(rover_learner_q(l, q1, 120));
    CHECK_OK(rover_learner_q(ref, q2, 120));
    assert_memory_equal(q1, q2, sizeof q1);
    /* Continuing gives the same as never having stopped. */
    log.stop_at = 0;
    CHECK_OK(rover_learner_run(l, 700));
    CHECK_OK(rover_learner_run(ref, 700));
    assert_int_equal(episodes(l), 1000);
    CHECK_OK(rover_learner_q(l, q1, 120));
    CHECK_OK(rover_learner_q(ref, q2, 120));
    assert_memory_equal(q1, q2, sizeof q1);
    /* Stopping at the very first report. */
    log.stop_at = 1050;
    log.calls = 0;
    EXPECT_STATUS(rover_learner_run(l, 5000), ROVER_E_CANCELLED);
    assert_int_equal(log.calls, 1);
    assert_int_equal(episodes(l), 1050);
    rover_learner_destroy(l);
    rover_learner_destroy(ref);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/* mean_return is the mean of the learning episodes since the previous report, and
   learning episode k is simulator episode (seed, k): checked with a learner that always
   leaves, whose episodes are those of the threshold-10 policy. */
static void progress_mean_return(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = abstraction(m, 6);
    const uint64_t seed = 21;
    rover_learner *l = learner(m, a, seed, 0.1, 0.0, 0.0);
    double q[120];
    for (int s = 0; s < 60; ++s) {
        q[2 * s + ROVER_CHOICE_LEAVE] = 0.0;
        q[2 * s + ROVER_CHOICE_INVESTIGATE] = -1e300;
    }
    CHECK_OK(rover_learner_set_q(l, q, 120));
    progress_log log;
    memset(&log, 0, sizeof log);
    CHECK_OK(rover_learner_set_progress(l, progress, 40, 0, &log));
    CHECK_OK(rover_learner_run(l, 400));
    assert_int_equal(log.calls, 10);

    rover_policy *never = NULL;
    CHECK_OK(rover_policy_create_threshold(&never, 10));
    double ret[400];
    rover_summary s;
    CHECK_OK(rover_evaluate(m, never, 400, seed, 1, &s, ret, 400));
    for (int i = 0; i < 10; ++i) {
        double sum = 0;
        for (int e = 40 * i; e < 40 * (i + 1); ++e) sum += ret[e];
        CHECK_REL(log.mean[i], sum / 40, 1e-12);
    }
    /* Investigate was never taken. */
    uint64_t v[120];
    CHECK_OK(rover_learner_visits(l, v, 120));
    for (int s2 = 0; s2 < 60; ++s2) assert_int_equal(v[2 * s2 + 1], 0);
    rover_policy_destroy(never);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void progress_eval_mean(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = abstraction(m, 6);
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 33));
    progress_log log;
    memset(&log, 0, sizeof log);
    log.learner = l;
    log.model = m;
    log.seed = 33;
    log.eval_episodes = 150;
    CHECK_OK(rover_learner_set_progress(l, progress, 200, 150, &log));
    CHECK_OK(rover_learner_run(l, 600));
    assert_int_equal(log.calls, 3);
    for (int i = 0; i < 3; ++i) assert_true(isfinite(log.eval[i]));
    assert_int_equal(log.eval_checked, 3);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void settings(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = abstraction(m, 6);
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 1));
    double v = NAN;
    /* The paper's settings. */
    CHECK_OK(rover_learner_get(l, "alpha", &v));
    CHECK_DBL_EQ(v, 0.01);
    CHECK_OK(rover_learner_get(l, "epsilon", &v));
    CHECK_DBL_EQ(v, 0.3);
    CHECK_OK(rover_learner_get(l, "initial_q", &v));
    CHECK_DBL_EQ(v, 0.0);
    double q[120];
    CHECK_OK(rover_learner_q(l, q, 120));
    for (int i = 0; i < 120; ++i) CHECK_DBL_EQ(q[i], 0.0);

    CHECK_OK(rover_learner_set(l, "alpha", 1.0));
    CHECK_OK(rover_learner_get(l, "alpha", &v));
    CHECK_DBL_EQ(v, 1.0);
    CHECK_OK(rover_learner_set(l, "alpha", 0.125));
    CHECK_OK(rover_learner_set(l, "epsilon", 0.0));
    CHECK_OK(rover_learner_set(l, "epsilon", 1.0));
    CHECK_OK(rover_learner_set(l, "epsilon", 0.5));
    const double bad_alpha[] = {0.0, -0.1, 1.0000001, NAN, INFINITY, -INFINITY};
    for (size_t i = 0; i < sizeof bad_alpha / sizeof bad_alpha[0]; ++i) {
        EXPECT_ERROR(rover_learner_set(l, "alpha", bad_alpha[i]), ROVER_E_INVALID_ARGUMENT, "alpha");
    }
    const double bad_eps[] = {-1e-9, 1.5, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad_eps / sizeof bad_eps[0]; ++i) {
        EXPECT_ERROR(rover_learner_set(l, "epsilon", bad_eps[i]), ROVER_E_INVALID_ARGUMENT, "epsilon");
    }
    EXPECT_ERROR(rover_learner_set(l, "initial_q", NAN), ROVER_E_INVALID_ARGUMENT, "initial_q");
    EXPECT_ERROR(rover_learner_set(l, "initial_q", -INFINITY), ROVER_E_INVALID_ARGUMENT, "initial_q");
    EXPECT_ERROR(rover_learner_set(l, "gamma", 0.5), ROVER_E_INVALID_ARGUMENT, "gamma");
    EXPECT_ERROR(rover_learner_get(l, "gamma", &v), ROVER_E_INVALID_ARGUMENT, "gamma");
    EXPECT_ERROR(rover_learner_set(l, NULL, 0.5), ROVER_E_INVALID_ARGUMENT, "name");
    /* Refused values changed nothing. */
    CHECK_OK(rover_learner_get(l, "alpha", &v));
    CHECK_DBL_EQ(v, 0.125);
    CHECK_OK(rover_learner_get(l, "epsilon", &v));
    CHECK_DBL_EQ(v, 0.5);

    /* initial_q resets every Q value and the episode count. */
    CHECK_OK(rover_learner_run(l, 50));
    assert_int_equal(episodes(l), 50);
    CHECK_OK(rover_learner_set(l, "initial_q", -2.5));
    CHECK_OK(rover_learner_get(l, "initial_q", &v));
    CHECK_DBL_EQ(v, -2.5);
    assert_int_equal(episodes(l), 0);
    CHECK_OK(rover_learner_q(l, q, 120));
    for (int i = 0; i < 120; ++i) CHECK_DBL_EQ(q[i], -2.5);
    /* ... and the other settings are kept. */
    CHECK_OK(rover_learner_get(l, "alpha", &v));
    CHECK_DBL_EQ(v, 0.125);

    /* Progress settings. */
    EXPECT_ERROR(rover_learner_set_progress(l, progress, 0, 0, NULL), ROVER_E_INVALID_ARGUMENT, "every");
    EXPECT_ERROR(rover_learner_set_progress(l, progress, 10, ROVER_MAX_EPISODES + 1, NULL), ROVER_E_INVALID_ARGUMENT,
                 "episodes");
    CHECK_OK(rover_learner_set_progress(l, NULL, 0, 0, NULL));
    /* Run counts. */
    EXPECT_ERROR(rover_learner_run(l, 0), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_learner_run(l, ROVER_MAX_EPISODES + 1), ROVER_E_INVALID_ARGUMENT, "episodes");
    assert_int_equal(episodes(l), 0);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void table_sizes(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 4, 2, 1, 3)); /* 240 states */
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 1));
    size_t n = 0;
    CHECK_OK(rover_learner_state_count(l, &n));
    assert_int_equal(n, 240);
    double q[482];
    uint64_t v[482];
    q[480] = q[481] = -9.0;
    v[480] = v[481] = 99;
    CHECK_OK(rover_learner_q(l, q, 482));
    CHECK_OK(rover_learner_visits(l, v, 482));
    CHECK_DBL_EQ(q[480], -9.0);
    assert_int_equal(v[480], 99);
    EXPECT_ERROR(rover_learner_q(l, q, 479), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_learner_visits(l, v, 479), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_learner_q(l, NULL, 480), ROVER_E_INVALID_ARGUMENT, "out");

    /* set_q needs exactly 2 * states finite values; a refusal changes nothing. */
    for (int i = 0; i < 480; ++i) q[i] = i * 0.5 - 7;
    CHECK_OK(rover_learner_set_q(l, q, 480));
    double back[480];
    CHECK_OK(rover_learner_q(l, back, 480));
    assert_memory_equal(back, q, sizeof back);
    double other[481];
    for (int i = 0; i < 481; ++i) other[i] = 1.0;
    EXPECT_ERROR(rover_learner_set_q(l, other, 479), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_learner_set_q(l, other, 481), ROVER_E_INVALID_ARGUMENT, "len");
    other[300] = NAN;
    EXPECT_ERROR(rover_learner_set_q(l, other, 480), ROVER_E_INVALID_ARGUMENT, "q[300]");
    other[300] = INFINITY;
    EXPECT_ERROR(rover_learner_set_q(l, other, 480), ROVER_E_INVALID_ARGUMENT, "q[300]");
    EXPECT_ERROR(rover_learner_set_q(l, NULL, 480), ROVER_E_INVALID_ARGUMENT, "q");
    CHECK_OK(rover_learner_q(l, back, 480));
    assert_memory_equal(back, q, sizeof back);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void create_errors_and_snapshot(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = abstraction(m, 6);
    rover_model *other = TEST_MODEL({"day_length", 13.0});
    rover_learner *l = (rover_learner *)&l;
    EXPECT_ERROR(rover_learner_create(&l, other, a, 1), ROVER_E_MISMATCH, "rover_learner_create");
    EXPECT_ERROR(rover_learner_create(&l, NULL, a, 1), ROVER_E_INVALID_ARGUMENT, "model");
    EXPECT_ERROR(rover_learner_create(&l, m, NULL, 1), ROVER_E_INVALID_ARGUMENT, "abstraction");
    EXPECT_ERROR(rover_learner_create(NULL, m, a, 1), ROVER_E_INVALID_ARGUMENT, "out");
    assert_true(l == (rover_learner *)&l);
    /* The learner keeps working after its model and abstraction are gone. */
    rover_learner *ref = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 4));
    CHECK_OK(rover_learner_create(&ref, m, a, 4));
    rover_model_destroy(m);
    rover_abstraction_destroy(a);
    CHECK_OK(rover_learner_run(l, 200));
    CHECK_OK(rover_learner_run(ref, 200));
    double q1[120], q2[120];
    CHECK_OK(rover_learner_q(l, q1, 120));
    CHECK_OK(rover_learner_q(ref, q2, 120));
    assert_memory_equal(q1, q2, sizeof q1);
    rover_policy *p = NULL;
    CHECK_OK(rover_learner_policy(l, &p));
    rover_learner_destroy(l);
    size_t n = 0;
    CHECK_OK(rover_policy_state_count(p, &n)); /* the policy outlives the learner */
    assert_int_equal(n, 60);
    rover_policy_destroy(p);
    rover_learner_destroy(ref);
    rover_model_destroy(other);
}

static void check_same_abstraction(const rover_abstraction *x, const rover_abstraction *y, const rover_model *m) {
    uint32_t bx[4] = {0}, by[4] = {1, 1, 1, 1};
    CHECK_OK(rover_abstraction_bins(x, bx));
    CHECK_OK(rover_abstraction_bins(y, by));
    assert_memory_equal(bx, by, sizeof bx);
    size_t nx = 0, ny = 1;
    CHECK_OK(rover_abstraction_state_count(x, &nx));
    CHECK_OK(rover_abstraction_state_count(y, &ny));
    assert_int_equal(nx, ny);
    /* Same index for every state of a few stochastic days. */
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 17));
    uint64_t rs = 3;
    for (int day = 0; day < 5; ++day) {
        for (int done = 0; !done;) {
            size_t ix = 0, iy = 1;
            CHECK_OK(rover_abstraction_index_sim(x, sim, &ix));
            CHECK_OK(rover_abstraction_index_sim(y, sim, &iy));
            assert_int_equal(ix, iy);
            CHECK_OK(rover_sim_step(sim, (int)(test_rand(&rs) % ROVER_ACTION_COUNT), NULL, &done));
        }
        CHECK_OK(rover_sim_reset_next(sim));
    }
    rover_sim_destroy(sim);
}

static void abstraction_and_seed(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 4, 2, 1, 3)); /* not the paper's: 240 states */
    const uint64_t seeds[] = {0, 1, 4, 0xFEEDFACE12345678ULL, UINT64_MAX};
    for (size_t i = 0; i < sizeof seeds / sizeof seeds[0]; ++i) {
        rover_learner *l = NULL;
        CHECK_OK(rover_learner_create(&l, m, a, seeds[i]));
        uint64_t seed = 12345;
        CHECK_OK(rover_learner_seed(l, &seed));
        assert_true(seed == seeds[i]);
        /* Learning changes neither the seed nor the abstraction. */
        CHECK_OK(rover_learner_run(l, 20));
        CHECK_OK(rover_learner_seed(l, &seed));
        assert_true(seed == seeds[i]);
        rover_abstraction *copy = (rover_abstraction *)&copy;
        CHECK_OK(rover_learner_abstraction(l, &copy));
        assert_true(copy != (rover_abstraction *)&copy && copy != a);
        check_same_abstraction(copy, a, m);
        /* A copy owned by the caller: it outlives the learner, and a second
           call gives another handle. */
        rover_abstraction *again = NULL;
        CHECK_OK(rover_learner_abstraction(l, &again));
        assert_true(again != copy);
        rover_learner_destroy(l);
        check_same_abstraction(copy, again, m);
        /* It can make a new learner and policies, like the original. */
        rover_learner *l2 = NULL;
        CHECK_OK(rover_learner_create(&l2, m, copy, seeds[i]));
        rover_abstraction_destroy(copy);
        rover_abstraction_destroy(again);
        size_t n = 0;
        CHECK_OK(rover_learner_state_count(l2, &n));
        assert_int_equal(n, 240);
        rover_learner_destroy(l2);
    }
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void abstraction_and_seed_errors(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = abstraction(m, 6);
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 9));
    rover_abstraction *out = (rover_abstraction *)&out;
    uint64_t seed = 777;
    EXPECT_ERROR(rover_learner_abstraction(NULL, &out), ROVER_E_INVALID_ARGUMENT, "rover_learner_abstraction");
    EXPECT_MESSAGE_HAS("'learner'");
    EXPECT_ERROR(rover_learner_abstraction(l, NULL), ROVER_E_INVALID_ARGUMENT, "rover_learner_abstraction");
    EXPECT_MESSAGE_HAS("'out'");
    EXPECT_ERROR(rover_learner_abstraction(NULL, NULL), ROVER_E_INVALID_ARGUMENT, "rover_learner_abstraction");
    assert_true(out == (rover_abstraction *)&out);
    EXPECT_ERROR(rover_learner_seed(NULL, &seed), ROVER_E_INVALID_ARGUMENT, "rover_learner_seed");
    EXPECT_MESSAGE_HAS("'learner'");
    EXPECT_ERROR(rover_learner_seed(l, NULL), ROVER_E_INVALID_ARGUMENT, "rover_learner_seed");
    EXPECT_MESSAGE_HAS("'out'");
    EXPECT_ERROR(rover_learner_seed(NULL, NULL), ROVER_E_INVALID_ARGUMENT, "rover_learner_seed");
    assert_true(seed == 777);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(one_decision_update),
        cmocka_unit_test(epsilon_one_takes_lower_value),
        cmocka_unit_test(exploration_rate),
        cmocka_unit_test(returns_to_the_end),
        cmocka_unit_test(later_visits_are_ignored),
        cmocka_unit_test(split_runs_equal_one_run),
        cmocka_unit_test(progress_reports),
        cmocka_unit_test(progress_cancel),
        cmocka_unit_test(progress_mean_return),
        cmocka_unit_test(progress_eval_mean),
        cmocka_unit_test(settings),
        cmocka_unit_test(table_sizes),
        cmocka_unit_test(create_errors_and_snapshot),
        cmocka_unit_test(abstraction_and_seed),
        cmocka_unit_test(abstraction_and_seed_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
