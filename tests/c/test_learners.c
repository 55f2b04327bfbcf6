/*
 * The learners of rover-mdp/learners.h (experimental): every-visit Monte
 * Carlo, Q-learning and SARSA(lambda), over the macro and the primitive
 * actions. Update rules are checked by hand on deterministic days; the
 * paper's first-visit Monte Carlo against the Q table of release 1.2's
 * learner; files round-trip for every algorithm and action set, and a
 * learner continued after a save/load matches one run uninterrupted.
 */
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/experimental.h"
#include "test_common.h"
#include "test_learner_helpers.h"

static const int kAlgorithms[] = {ROVER_LEARNER_MC, ROVER_LEARNER_MC_EVERY, ROVER_LEARNER_Q, ROVER_LEARNER_SARSA,
                                  ROVER_LEARNER_HIERARCHICAL};
#define ALGORITHM_COUNT 5


/* FNV-1a over the bytes of the Q table. */
static uint64_t q_hash(const rover_learner *l) {
    size_t n = values_of(l);
    double *q = q_of(l);
    uint64_t h = 14695981039346656037ull;
    const unsigned char *b = (const unsigned char *)q;
    for (size_t i = 0; i < n * sizeof *q; ++i) {
        h ^= b[i];
        h *= 1099511628211ull;
    }
    free(q);
    return h;
}

/* FNV-1a over the bytes of H and its counts (a hierarchical learner's), or 0 without H. */
static uint64_t high_hash(const rover_learner *l) {
    size_t n = 0;
    CHECK_OK(rover_learner_high_count(l, &n));
    if (n == 0) return 0;
    double *h = malloc(n * sizeof *h);
    uint64_t *v = malloc(n * sizeof *v);
    assert_non_null(h);
    assert_non_null(v);
    CHECK_OK(rover_learner_high(l, h, n));
    CHECK_OK(rover_learner_high_visits(l, v, n));
    uint64_t x = 14695981039346656037ull;
    const unsigned char *b = (const unsigned char *)h;
    for (size_t i = 0; i < n * sizeof *h; ++i) x = (x ^ b[i]) * 1099511628211ull;
    b = (const unsigned char *)v;
    for (size_t i = 0; i < n * sizeof *v; ++i) x = (x ^ b[i]) * 1099511628211ull;
    free(h);
    free(v);
    return x;
}

static void test_names(void **state) {
    (void)state;
    const char *names[] = {"mc", "mc-every", "q", "sarsa", "hierarchical"};
    for (int i = 0; i < ALGORITHM_COUNT; ++i) {
        const char *n = NULL;
        int back = -1;
        CHECK_OK(rover_learner_algorithm_name(kAlgorithms[i], &n));
        assert_string_equal(n, names[i]);
        CHECK_OK(rover_learner_algorithm_parse(n, &back));
        assert_int_equal(back, kAlgorithms[i]);
    }
    const char *n = NULL;
    int back = -1;
    EXPECT_ERROR(rover_learner_algorithm_name(ALGORITHM_COUNT, &n), ROVER_E_INVALID_ARGUMENT, "algorithm");
    EXPECT_ERROR(rover_learner_algorithm_parse("td", &back), ROVER_E_INVALID_ARGUMENT, "td");
    assert_int_equal(back, -1);
}

/*
 * The paper's learner is unchanged: the hash of its Q table after 100,000
 * episodes (seed 1, the paper's settings and abstraction) is the one the
 * library of commit 33773e0 (before the other algorithms) gives, through both
 * creation calls.
 */
#define MC_SEED1_100K_HASH 0x6607949d55b1055eull
static void test_mc_unchanged(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
    rover_learner *old = NULL;
    CHECK_OK(rover_learner_create(&old, m, a, 1));
    CHECK_OK(rover_learner_run(old, 100000));
    rover_learner *ext = make(m, ROVER_LEARNER_MC, ROVER_ACTIONS_MACRO, NULL, 1, 0.01, 0.3);
    CHECK_OK(rover_learner_run(ext, 100000));
    uint64_t h = q_hash(old);
    print_message("mc seed 1, 100000 episodes: Q hash 0x%016llx\n", (unsigned long long)h);
    assert_true(h == MC_SEED1_100K_HASH);
    assert_true(q_hash(ext) == h);
    rover_learner_destroy(old);
    rover_learner_destroy(ext);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/*
 * Three decisions a day when the rover always investigates (day 12 h,
 * investigate 2 h, drive 2.5 h, no energy, storage never used: decisions at
 * time bins 0, 2 and 4 of 6), epsilon 0 and Q starting at 0: ties go to
 * investigate and Q(leave) stays 0, so every algorithm investigates at all
 * three decisions. The rewards are read from a simulator on the same
 * stream, and the first episode's Q is checked against each rule.
 */
static void test_rules_by_hand(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"traverse_time_min", 2.5}, {"traverse_time_max", 2.5}, {"traverse_energy_rate", 0.0},
                                {"picture_energy", 0.0}, {"spectrometer_energy", 0.0},
                                {"picture_storage_probability", 0.0});
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 3));
    CHECK_OK(rover_sim_reset(sim, 3, 0));
    size_t s[3];
    double r[3];
    for (int k = 0; k < 3; ++k) {
        int done = -1;
        CHECK_OK(rover_abstraction_index_sim(a, sim, &s[k]));
        CHECK_OK(rover_sim_decide(sim, ROVER_CHOICE_INVESTIGATE, &r[k], &done));
        assert_int_equal(done, k == 2);
    }
    assert_true(s[0] != s[1] && s[1] != s[2] && s[0] != s[2]);
    const double alpha = 0.1, lambda = 0.5;
    for (int i = 0; i < 4; ++i) {
        rover_learner *l = make(m, kAlgorithms[i], ROVER_ACTIONS_MACRO, a, 3, alpha, 0.0);
        CHECK_OK(rover_learner_set(l, "lambda", lambda));
        CHECK_OK(rover_learner_run(l, 1));
        double *q = q_of(l);
        double expect[3];
        if (kAlgorithms[i] == ROVER_LEARNER_MC || kAlgorithms[i] == ROVER_LEARNER_MC_EVERY) {
            /* (1 - alpha) * 0 + alpha * G, G the return from the decision on. */
            double g2 = r[2], g1 = r[1] + g2, g0 = r[0] + g1;
            expect[0] = (1.0 - alpha) * 0.0 + alpha * g0;
            expect[1] = (1.0 - alpha) * 0.0 + alpha * g1;
            expect[2] = (1.0 - alpha) * 0.0 + alpha * g2;
        } else if (kAlgorithms[i] == ROVER_LEARNER_Q) {
            /* Each target sees the next state's Q, still 0. */
            for (int k = 0; k < 3; ++k) expect[k] = 0.0 + alpha * (r[k] + 0.0 - 0.0);
        } else {
            /* delta_k = r_k (the next pair's Q still 0); the trace of
               decision j at step k is lambda^(k - j). */
            double q0 = 0.0, q1 = 0.0, q2 = 0.0;
            q0 += alpha * r[0] * 1.0;
            q0 += alpha * r[1] * lambda;
            q1 += alpha * r[1] * 1.0;
            q0 += alpha * r[2] * (lambda * lambda);
            q1 += alpha * r[2] * lambda;
            q2 += alpha * r[2] * 1.0;
            expect[0] = q0, expect[1] = q1, expect[2] = q2;
        }
        for (int k = 0; k < 3; ++k) {
            CHECK_NEAR(q[2 * s[k] + 1], expect[k], 1e-12);
            CHECK_NEAR(q[2 * s[k]], 0.0, 0.0);
        }
        free(q);
        /* A second episode: Q-learning's targets now see the first episode's values. */
        if (kAlgorithms[i] == ROVER_LEARNER_Q) {
            double before[3];
            double *q1 = q_of(l);
            for (int k = 0; k < 3; ++k) before[k] = q1[2 * s[k] + 1];
            free(q1);
            CHECK_OK(rover_sim_reset(sim, 3, 1));
            size_t t[3];
            double rr[3];
            int n = 0, done = 0;
            while (!done) {
                assert_true(n < 3);
                CHECK_OK(rover_abstraction_index_sim(a, sim, &t[n]));
                CHECK_OK(rover_sim_decide(sim, ROVER_CHOICE_INVESTIGATE, &rr[n], &done));
                ++n;
            }
            CHECK_OK(rover_learner_run(l, 1));
            double *q2 = q_of(l);
            /* The same three time bins; importance may differ. Replay the rule. */
            double *mine = q_of(l);
            double *start = malloc(values_of(l) * sizeof *start);
            assert_non_null(start);
            for (size_t v = 0; v < values_of(l); ++v) start[v] = 0.0;
            for (int k = 0; k < 3; ++k) start[2 * s[k] + 1] = before[k];
            for (int k = 0; k < n; ++k) {
                size_t sa = 2 * t[k] + 1;
                if (k + 1 < n) {
                    size_t nx = t[k + 1];
                    double mx = start[2 * nx] > start[2 * nx + 1] ? start[2 * nx] : start[2 * nx + 1];
                    start[sa] += alpha * (rr[k] + mx - start[sa]);
                } else {
                    start[sa] += alpha * (rr[k] - start[sa]);
                }
            }
            for (size_t v = 0; v < values_of(l); ++v) CHECK_NEAR(q2[v], start[v], 1e-12);
            free(q2);
            free(mine);
            free(start);
        }
        rover_learner_destroy(l);
    }
    rover_sim_destroy(sim);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/* Every-visit differs from first-visit exactly when a pair repeats: with one time bin it does. */
static void test_every_visit_differs(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 1, 1, 1, 1));
    rover_learner *first = make(m, ROVER_LEARNER_MC, ROVER_ACTIONS_MACRO, a, 5, 0.1, 0.3);
    rover_learner *every = make(m, ROVER_LEARNER_MC_EVERY, ROVER_ACTIONS_MACRO, a, 5, 0.1, 0.3);
    CHECK_OK(rover_learner_run(first, 50));
    CHECK_OK(rover_learner_run(every, 50));
    uint64_t vf[20], ve[20];
    CHECK_OK(rover_learner_visits(first, vf, 20));
    CHECK_OK(rover_learner_visits(every, ve, 20));
    uint64_t sf = 0, se = 0;
    for (int i = 0; i < 20; ++i) {
        sf += vf[i];
        se += ve[i];
        assert_true(ve[i] >= vf[i]);
    }
    assert_true(se > sf);
    assert_true(q_hash(first) != q_hash(every));
    rover_learner_destroy(first);
    rover_learner_destroy(every);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/* The primitive action set: tables of 6 x states x 4, a policy that acts and does not choose. */
static void test_primitive(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    for (int i = 0; i < ALGORITHM_COUNT; ++i) {
        rover_learner *l = make(m, kAlgorithms[i], ROVER_ACTIONS_PRIMITIVE, NULL, 2, 0.05, 0.2);
        size_t states = 0, actions = 0;
        CHECK_OK(rover_learner_state_count(l, &states));
        CHECK_OK(rover_learner_action_count(l, &actions));
        assert_int_equal(states, 360);
        assert_int_equal(actions, 4);
        rover_learner_options o;
        CHECK_OK(rover_learner_options_init(&o, ROVER_LEARNER_OPTIONS_VERSION));
        CHECK_OK(rover_learner_options_get(l, &o));
        assert_int_equal(o.algorithm, kAlgorithms[i]);
        assert_int_equal(o.actions, ROVER_ACTIONS_PRIMITIVE);
        CHECK_OK(rover_learner_run(l, 2000));
        uint64_t visits[1440];
        CHECK_OK(rover_learner_visits(l, visits, 1440));
        uint64_t picture = 0;
        for (int s = 0; s < 360; ++s) picture += visits[4 * s + ROVER_ACTION_PICTURE];
        assert_true(picture > 0);
        rover_policy *p = NULL;
        CHECK_OK(rover_learner_policy(l, &p));
        int kind = -1, set = -1;
        CHECK_OK(rover_policy_kind_get(p, &kind));
        assert_int_equal(kind, ROVER_POLICY_TABULAR_PRIMITIVE);
        CHECK_OK(rover_policy_action_set(p, &set));
        assert_int_equal(set, ROVER_SOLVER_PRIMITIVE);
        rover_sim *sim = NULL;
        CHECK_OK(rover_sim_create(&sim, m, 0));
        int act = -1, choice = -1;
        CHECK_OK(rover_policy_act(p, sim, &act));
        assert_true(act >= 0 && act <= 3);
        EXPECT_ERROR(rover_policy_choose(p, sim, &choice), ROVER_E_INVALID_ARGUMENT, "primitive");
        /* The greedy action of the start state is Q's argmax. */
        double *q = q_of(l);
        size_t s0 = 0;
        rover_abstraction *a = NULL;
        CHECK_OK(rover_policy_abstraction(p, &a));
        CHECK_OK(rover_abstraction_index_sim(a, sim, &s0));
        const double *row = q + 4 * (s0 * 6);
        for (int b = 0; b < 4; ++b) assert_true(row[act] >= row[b]);
        free(q);
        rover_summary sum;
        CHECK_OK(rover_evaluate(m, p, 200, 1, 1, &sum, NULL, 0));
        assert_true(sum.mean > 0.0);
        /* Saved and loaded as a policy file (kind tabular-primitive): the same returns. */
        char dir[512], path[600];
        test_mkdtemp(dir, sizeof dir);
        snprintf(path, sizeof path, "%s/p.json", dir);
        CHECK_OK(rover_policy_save(p, m, path));
        char *text = test_read_file(path, NULL);
        assert_non_null(strstr(text, "\"tabular-primitive\""));
        free(text);
        rover_policy *back = NULL;
        CHECK_OK(rover_policy_load(&back, m, path, 0));
        CHECK_OK(rover_policy_kind_get(back, &kind));
        assert_int_equal(kind, ROVER_POLICY_TABULAR_PRIMITIVE);
        rover_summary again;
        CHECK_OK(rover_evaluate(m, back, 200, 1, 1, &again, NULL, 0));
        assert_true(again.mean == sum.mean);
        /* Compared with a threshold policy like any other. */
        rover_policy *th = NULL;
        CHECK_OK(rover_policy_create_threshold(&th, 3));
        rover_ttest_result t;
        CHECK_OK(rover_compare(m, back, th, 200, 1, 1, ROVER_TTEST_WELCH, &t));
        assert_true(t.a.mean == sum.mean);
        int32_t th_out[8];
        size_t bins = 0;
        EXPECT_ERROR(rover_policy_thresholds(back, th_out, 8, &bins), ROVER_E_INVALID_ARGUMENT, "primitive");
        rover_policy_destroy(th);
        rover_policy_destroy(back);
        rover_abstraction_destroy(a);
        rover_sim_destroy(sim);
        rover_policy_destroy(p);
        rover_learner_destroy(l);
    }
    rover_model_destroy(m);
}

/*
 * Each algorithm and action set: save, load, continue; the result equals
 * one uninterrupted run, and the file keeps the algorithm and action set.
 * Also through a learner large enough for the binary format.
 */
static void round_trip(const rover_model *m, const rover_abstraction *a, int algorithm, int actions,
                       uint64_t first, uint64_t more, const char *path) {
    rover_learner *whole = make(m, algorithm, actions, a, 11, 0.05, 0.3);
    CHECK_OK(rover_learner_set(whole, "lambda", 0.6));
    CHECK_OK(rover_learner_run(whole, first + more));
    rover_learner *part = make(m, algorithm, actions, a, 11, 0.05, 0.3);
    CHECK_OK(rover_learner_set(part, "lambda", 0.6));
    CHECK_OK(rover_learner_run(part, first));
    CHECK_OK(rover_learner_save(part, path));
    rover_learner *back = NULL;
    CHECK_OK(rover_learner_load(&back, m, path, 0));
    rover_learner_options o;
    CHECK_OK(rover_learner_options_init(&o, ROVER_LEARNER_OPTIONS_VERSION));
    CHECK_OK(rover_learner_options_get(back, &o));
    assert_int_equal(o.algorithm, algorithm);
    assert_int_equal(o.actions, actions);
    double lambda = 0.0;
    CHECK_OK(rover_learner_get(back, "lambda", &lambda));
    assert_true(lambda == 0.6 || algorithm == ROVER_LEARNER_MC);
    assert_true(q_hash(back) == q_hash(part));
    assert_true(high_hash(back) == high_hash(part));
    CHECK_OK(rover_learner_run(back, more));
    assert_true(q_hash(back) == q_hash(whole));
    /* H too: resuming a hierarchical learner needs it. */
    assert_true(high_hash(back) == high_hash(whole));
    if (algorithm == ROVER_LEARNER_HIERARCHICAL) assert_true(high_hash(whole) != high_hash(part));
    /* The file also loads as the learner's greedy policy. */
    rover_policy *p = NULL, *g = NULL;
    CHECK_OK(rover_policy_load(&p, m, path, 0));
    CHECK_OK(rover_learner_policy(part, &g));
    rover_summary sp, sg;
    CHECK_OK(rover_evaluate(m, p, 300, 4, 1, &sp, NULL, 0));
    CHECK_OK(rover_evaluate(m, g, 300, 4, 1, &sg, NULL, 0));
    assert_true(sp.mean == sg.mean);
    rover_policy_destroy(p);
    rover_policy_destroy(g);
    rover_learner_destroy(back);
    rover_learner_destroy(part);
    rover_learner_destroy(whole);
}

static void test_files(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    char dir[512], path[600];
    test_mkdtemp(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/l.json", dir);
    for (int i = 0; i < ALGORITHM_COUNT; ++i) {
        round_trip(m, NULL, kAlgorithms[i], ROVER_ACTIONS_MACRO, 300, 200, path);
        round_trip(m, NULL, kAlgorithms[i], ROVER_ACTIONS_PRIMITIVE, 300, 200, path);
    }
    /* The paper's learner keeps format version 1 and no algorithm field; the others are version 3. */
    rover_learner *l = make(m, ROVER_LEARNER_MC, ROVER_ACTIONS_MACRO, NULL, 1, 0.01, 0.3);
    CHECK_OK(rover_learner_save(l, path));
    char *text = test_read_file(path, NULL);
    assert_non_null(strstr(text, "\"version\": 1"));
    assert_null(strstr(text, "\"algorithm\""));
    free(text);
    rover_learner_destroy(l);
    l = make(m, ROVER_LEARNER_Q, ROVER_ACTIONS_MACRO, NULL, 1, 0.01, 0.3);
    CHECK_OK(rover_learner_save(l, path));
    text = test_read_file(path, NULL);
    assert_non_null(strstr(text, "\"version\": 3"));
    assert_non_null(strstr(text, "\"algorithm\": \"q\""));
    /* An unknown algorithm name is refused. */
    char *at = strstr(text, "\"algorithm\": \"q\"");
    memcpy(at, "\"algorithm\": \"z\"", 16);
    test_write_text(path, text);
    free(text);
    rover_learner *bad = NULL;
    EXPECT_ERROR(rover_learner_load(&bad, m, path, 0), ROVER_E_PARSE, "algorithm");
    assert_null(bad);
    rover_learner_destroy(l);
    /* A hierarchical learner's file without its H is refused, not loaded with H at 0. */
    l = make(m, ROVER_LEARNER_HIERARCHICAL, ROVER_ACTIONS_MACRO, NULL, 1, 0.01, 0.3);
    CHECK_OK(rover_learner_run(l, 50));
    CHECK_OK(rover_learner_save(l, path));
    text = test_read_file(path, NULL);
    assert_non_null(strstr(text, "\"high\": ["));
    at = strstr(text, "\"high\": [");
    memcpy(at, "\"hugh\"", 6);
    test_write_text(path, text);
    free(text);
    EXPECT_ERROR(rover_learner_load(&bad, m, path, 0), ROVER_E_PARSE, "high");
    assert_null(bad);
    rover_learner_destroy(l);
    /* Binary (version 4): 1000 time bins x 10 = 10,000 states, 240,000 primitive values. */
    rover_abstraction *big = NULL;
    CHECK_OK(rover_abstraction_create(&big, m, 1000, 1, 1, 1));
    snprintf(path, sizeof path, "%s/l.bin", dir);
    round_trip(m, big, ROVER_LEARNER_SARSA, ROVER_ACTIONS_PRIMITIVE, 50, 50, path);
    text = test_read_file(path, NULL);
    assert_true((unsigned char)text[0] == 0x89);
    assert_non_null(strstr(text + 12, "\"version\": 4"));
    free(text);
    /* The hierarchical learner's binary file carries H after Q and the visits. */
    round_trip(m, big, ROVER_LEARNER_HIERARCHICAL, ROVER_ACTIONS_PRIMITIVE, 50, 50, path);
    text = test_read_file(path, NULL);
    assert_non_null(strstr(text + 12, "\"algorithm\": \"hierarchical\""));
    assert_non_null(strstr(text + 12, "then high float64"));
    free(text);
    rover_abstraction_destroy(big);
    rover_model_destroy(m);
}

/* lambda is checked; the limit on Q values holds for primitive learners. */
static void test_settings(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_learner *l = make(m, ROVER_LEARNER_SARSA, ROVER_ACTIONS_MACRO, NULL, 1, 0.01, 0.3);
    double v = -1.0;
    CHECK_OK(rover_learner_get(l, "lambda", &v));
    assert_true(v == 0.8);
    EXPECT_ERROR(rover_learner_set(l, "lambda", 1.5), ROVER_E_INVALID_ARGUMENT, "lambda");
    EXPECT_ERROR(rover_learner_set(l, "lambda", NAN), ROVER_E_INVALID_ARGUMENT, "lambda");
    rover_learner_destroy(l);
    rover_abstraction *huge = NULL;
    CHECK_OK(rover_abstraction_create(&huge, m, 1000, 1000, 1, 1));
    rover_learner_options o;
    CHECK_OK(rover_learner_options_init(&o, ROVER_LEARNER_OPTIONS_VERSION));
    o.actions = ROVER_ACTIONS_PRIMITIVE;
    o.abstraction = huge;
    rover_learner *none = NULL;
    EXPECT_ERROR(rover_learner_create_ext(&none, m, &o), ROVER_E_LIMIT, "Q values");
    assert_null(none);
    o.algorithm = 7;
    o.actions = ROVER_ACTIONS_MACRO;
    o.abstraction = NULL;
    EXPECT_ERROR(rover_learner_create_ext(&none, m, &o), ROVER_E_INVALID_ARGUMENT, "algorithm");
    rover_abstraction_destroy(huge);
    rover_model_destroy(m);
}

/* The warm start's mapping (learners.h), entry by entry, from a macro
 * learner that has learned; then the refusals, each leaving the target as
 * it was; then a warm-started learner runs (its table moves). */
static void test_warm_start(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 4, 2, 1, 1));
    rover_learner *macro = make(m, ROVER_LEARNER_MC, ROVER_ACTIONS_MACRO, a, 5, 0.1, 0.3);
    CHECK_OK(rover_learner_run(macro, 3000));
    rover_learner *prim = make(m, ROVER_LEARNER_Q, ROVER_ACTIONS_PRIMITIVE, a, 6, 0.05, 0.1);
    CHECK_OK(rover_learner_warm_start(prim, macro));
    size_t abstract = 0;
    CHECK_OK(rover_abstraction_state_count(a, &abstract));
    double *mq = q_of(macro), *pq = q_of(prim);
    size_t differ = 0;
    for (size_t i = 0; i < abstract; ++i) {
        const double leave = mq[2 * i], investigate = mq[2 * i + 1];
        const double low = (leave < investigate ? leave : investigate) - 1.0;
        if (leave != investigate) ++differ;
        for (int p = 0; p < 3; ++p) {
            for (int g = 0; g < 2; ++g) {
                const double *row = pq + 4 * ((i * 3 + (size_t)p) * 2 + (size_t)g);
                assert_true(row[ROVER_ACTION_LEAVE] == leave);
                assert_true(row[ROVER_ACTION_PICTURE] == (p < 2 ? investigate : low));
                assert_true(row[ROVER_ACTION_SPECTROMETER] == (g == 0 ? investigate : low));
                assert_true(row[ROVER_ACTION_WAIT] == low);
            }
        }
    }
    assert_true(differ > 0); /* the macro learner did learn: the check is not of a constant table */
    size_t n = values_of(prim);
    uint64_t *v = malloc(n * sizeof *v);
    assert_non_null(v);
    CHECK_OK(rover_learner_visits(prim, v, n));
    for (size_t k = 0; k < n; ++k) assert_true(v[k] == 0);
    free(v);
    uint64_t episodes = 1;
    CHECK_OK(rover_learner_episodes(prim, &episodes));
    assert_true(episodes == 0);

    /* Refusals. */
    const uint64_t before = q_hash(prim);
    EXPECT_ERROR(rover_learner_warm_start(macro, macro), ROVER_E_INVALID_ARGUMENT, "primitive");
    EXPECT_ERROR(rover_learner_warm_start(prim, prim), ROVER_E_INVALID_ARGUMENT, "macro");
    EXPECT_ERROR(rover_learner_warm_start(NULL, macro), ROVER_E_INVALID_ARGUMENT, "learner");
    EXPECT_ERROR(rover_learner_warm_start(prim, NULL), ROVER_E_INVALID_ARGUMENT, "from");
    rover_learner *paper = make(m, ROVER_LEARNER_MC, ROVER_ACTIONS_MACRO, NULL, 5, 0.1, 0.3);
    EXPECT_ERROR(rover_learner_warm_start(prim, paper), ROVER_E_MISMATCH, "abstractions");
    rover_model *other = NULL;
    CHECK_OK(rover_model_create(&other));
    CHECK_OK(rover_model_set(other, "wait_time", 0.3));
    rover_abstraction *oa = NULL;
    CHECK_OK(rover_abstraction_create(&oa, other, 4, 2, 1, 1));
    rover_learner *foreign = make(other, ROVER_LEARNER_MC, ROVER_ACTIONS_MACRO, oa, 5, 0.1, 0.3);
    EXPECT_ERROR(rover_learner_warm_start(prim, foreign), ROVER_E_MISMATCH, "models");
    assert_true(q_hash(prim) == before);

    /* With one storage bin per storage value (the default capacity is 4),
     * bin 0 is an empty storage: there a picture cannot start, and its
     * value is m; in the other bins it is I. */
    rover_abstraction *sa = NULL;
    CHECK_OK(rover_abstraction_create(&sa, m, 2, 1, 5, 1));
    rover_learner *smacro = make(m, ROVER_LEARNER_MC, ROVER_ACTIONS_MACRO, sa, 5, 0.1, 0.3);
    CHECK_OK(rover_learner_run(smacro, 3000));
    rover_learner *sprim = make(m, ROVER_LEARNER_MC, ROVER_ACTIONS_PRIMITIVE, sa, 6, 0.05, 0.1);
    CHECK_OK(rover_learner_warm_start(sprim, smacro));
    double *smq = q_of(smacro), *spq = q_of(sprim);
    for (size_t i = 0; i < 100; ++i) { /* index (t * 5 + storage bin) * 10 + importance */
        const double investigate = smq[2 * i + 1];
        const double low = (smq[2 * i] < investigate ? smq[2 * i] : investigate) - 1.0;
        const int empty = (i / 10) % 5 == 0;
        const double *row = spq + 4 * ((i * 3) * 2); /* p = 0, g = 0 */
        assert_true(row[ROVER_ACTION_PICTURE] == (empty ? low : investigate));
        assert_true(row[ROVER_ACTION_SPECTROMETER] == investigate);
    }
    free(smq);
    free(spq);
    rover_learner_destroy(sprim);
    rover_learner_destroy(smacro);
    rover_abstraction_destroy(sa);

    /* It learns on from there; once it has, a second warm start is refused. */
    CHECK_OK(rover_learner_run(prim, 500));
    assert_true(q_hash(prim) != before);
    EXPECT_ERROR(rover_learner_warm_start(prim, macro), ROVER_E_INVALID_ARGUMENT, "already learned");

    free(mq);
    free(pq);
    rover_learner_destroy(foreign);
    rover_abstraction_destroy(oa);
    rover_model_destroy(other);
    rover_learner_destroy(paper);
    rover_learner_destroy(prim);
    rover_learner_destroy(macro);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/*
 * The hierarchical learner (docs/learners.md, "hierarchical"), replayed: a
 * day's decisions are read from a simulator on the learner's stream under
 * the actions the learner takes (epsilon 0: its greedy ones, which the
 * tables below keep fixed), and the documented rule is applied to copies of
 * Q and H here, from the text, then compared with the learner's tables.
 */
typedef struct hier_step {
    size_t x;        /* learner state */
    int a;           /* action */
    double r;        /* reward */
    int done;        /* the day ended with this decision */
    int exits;       /* it ended at the next site (an arrival) */
    size_t next;     /* learner state of the next decision */
    size_t arrival;  /* resource state of that arrival */
} hier_step;

/* Resource state (time, battery, storage bins) of the simulator: the abstract state without importance. */
static size_t resource_of(const rover_abstraction *a, const rover_sim *sim) {
    size_t i = 0;
    CHECK_OK(rover_abstraction_index_sim(a, sim, &i));
    return i / 10; /* one difficulty bin in these tests */
}

static size_t learner_state_of(const rover_abstraction *a, const rover_sim *sim, int primitive) {
    size_t i = 0;
    CHECK_OK(rover_abstraction_index_sim(a, sim, &i));
    if (!primitive) return i;
    test_obs o = test_observe(sim);
    return (i * 3 + (size_t)o.v[ROVER_OBS_PICTURES]) * 2 + (size_t)o.v[ROVER_OBS_SPECTROMETER];
}

/* The day (seed, k): macro, always investigate; primitive, a picture on
 * arrival then leave, or (pictures_forever) pictures all day. Zero-energy
 * models: every leave drives. Returns the decisions and the first resource state. */
static int replay_day(const rover_model *m, const rover_abstraction *a, uint64_t seed, uint64_t k, int primitive,
                      int pictures_forever, hier_step *out, int max, size_t *h0) {
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, seed));
    CHECK_OK(rover_sim_reset(sim, seed, k));
    *h0 = resource_of(a, sim);
    int n = 0, done = 0;
    while (!done) {
        assert_true(n < max);
        hier_step *st = &out[n++];
        st->x = learner_state_of(a, sim, primitive);
        if (!primitive) {
            st->a = ROVER_CHOICE_INVESTIGATE;
            CHECK_OK(rover_sim_decide(sim, st->a, &st->r, &done));
            st->exits = 1;
        } else {
            test_obs o = test_observe(sim);
            st->a = pictures_forever || o.v[ROVER_OBS_PICTURES] == 0 ? ROVER_ACTION_PICTURE : ROVER_ACTION_LEAVE;
            CHECK_OK(rover_sim_step(sim, st->a, &st->r, &done));
            st->exits = st->a == ROVER_ACTION_LEAVE;
        }
        st->done = done;
        if (!done) {
            st->next = learner_state_of(a, sim, primitive);
            st->arrival = resource_of(a, sim);
        }
    }
    rover_sim_destroy(sim);
    return n;
}

/* The rule, as docs/learners.md states it. */
static void hier_rule(double *q, double *h, uint64_t *hv, size_t na, size_t h0, const hier_step *st, int n,
                      double alpha) {
    size_t cur = h0;
    double site = 0.0;
    for (int k = 0; k < n; ++k) {
        const size_t sa = na * st[k].x + (size_t)st[k].a;
        site += st[k].r;
        if (st[k].done) {
            q[sa] += alpha * (st[k].r - q[sa]);
            h[cur] += alpha * (site - h[cur]);
            ++hv[cur];
            return;
        }
        if (st[k].exits) {
            const double v = h[st[k].arrival];
            q[sa] += alpha * (st[k].r + v - q[sa]);
            h[cur] += alpha * (site + v - h[cur]);
            ++hv[cur];
            cur = st[k].arrival;
            site = 0.0;
        } else {
            double mx = q[na * st[k].next];
            for (size_t b = 1; b < na; ++b) mx = q[na * st[k].next + b] > mx ? q[na * st[k].next + b] : mx;
            q[sa] += alpha * (st[k].r + mx - q[sa]);
        }
    }
    fail_msg("the replayed day did not end");
}

/* Replays the next `episodes` episodes of `l` (seed 3) on the tables q, h, hv, runs them, and compares. */
static void check_replay(const rover_model *m, const rover_abstraction *a, rover_learner *l, int primitive,
                         int pictures_forever, uint64_t episodes, double alpha, double *q, double *h, uint64_t *hv,
                         int *arrivals) {
    const size_t na = primitive ? 4 : 2, nv = values_of(l);
    size_t nh = 0;
    CHECK_OK(rover_learner_high_count(l, &nh));
    hier_step st[512];
    *arrivals = 0;
    uint64_t first = 0;
    CHECK_OK(rover_learner_episodes(l, &first));
    for (uint64_t k = first; k < first + episodes; ++k) {
        size_t h0 = 0;
        const int n = replay_day(m, a, 3, k, primitive, pictures_forever, st, 512, &h0);
        for (int i = 0; i < n; ++i) *arrivals += !st[i].done && st[i].exits;
        hier_rule(q, h, hv, na, h0, st, n, alpha);
    }
    CHECK_OK(rover_learner_run(l, episodes));
    double *lq = q_of(l);
    double *lh = malloc(nh * sizeof *lh);
    uint64_t *lv = malloc(nh * sizeof *lv);
    assert_non_null(lh);
    assert_non_null(lv);
    CHECK_OK(rover_learner_high(l, lh, nh));
    CHECK_OK(rover_learner_high_visits(l, lv, nh));
    for (size_t v = 0; v < nv; ++v) CHECK_NEAR(lq[v], q[v], 1e-12);
    for (size_t i = 0; i < nh; ++i) {
        CHECK_NEAR(lh[i], h[i], 1e-12);
        assert_true(lv[i] == hv[i]);
    }
    free(lq);
    free(lh);
    free(lv);
}

static void test_hierarchical_by_hand(void **state) {
    (void)state;
    const double alpha = 0.1;
    /* Macro: the three-decision day of test_rules_by_hand, two episodes; every decision is an exit. */
    {
        rover_model *m = TEST_MODEL({"traverse_time_min", 2.5}, {"traverse_time_max", 2.5},
                                    {"traverse_energy_rate", 0.0}, {"picture_energy", 0.0},
                                    {"spectrometer_energy", 0.0}, {"picture_storage_probability", 0.0});
        rover_abstraction *a = NULL;
        CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
        rover_learner *l = make(m, ROVER_LEARNER_HIERARCHICAL, ROVER_ACTIONS_MACRO, a, 3, alpha, 0.0);
        size_t nh = 0;
        CHECK_OK(rover_learner_high_count(l, &nh));
        assert_int_equal(nh, 6); /* time bins only */
        double q[120] = {0}, h[6] = {0};
        uint64_t hv[6] = {0};
        int arrivals = 0;
        check_replay(m, a, l, 0, 0, 1, alpha, q, h, hv, &arrivals);
        /* By hand: H and Q start at 0, so Q[s_k][investigate] = H[h_k] = alpha * r_k. */
        hier_step st[8];
        size_t h0 = 0;
        const int n = replay_day(m, a, 3, 0, 0, 0, st, 8, &h0);
        assert_int_equal(n, 3);
        assert_int_equal(arrivals, 2);
        for (int k = 0; k < 3; ++k) {
            const size_t hk = k == 0 ? h0 : st[k - 1].arrival;
            CHECK_NEAR(q[2 * st[k].x + 1], alpha * st[k].r, 1e-15);
            CHECK_NEAR(h[hk], alpha * st[k].r, 1e-15);
            assert_true(hv[hk] == 1);
        }
        /* The second day bootstraps on the first day's H. */
        check_replay(m, a, l, 0, 0, 1, alpha, q, h, hv, &arrivals);
        rover_learner_destroy(l);
        rover_abstraction_destroy(a);
        rover_model_destroy(m);
    }
    /* Primitive: one picture per site (0.5 h), then leave (2.5 h). */
    {
        rover_model *m = TEST_MODEL({"traverse_time_min", 2.5}, {"traverse_time_max", 2.5},
                                    {"traverse_energy_rate", 0.0}, {"picture_energy", 0.0},
                                    {"spectrometer_energy", 0.0}, {"picture_storage_probability", 0.0},
                                    {"picture_time_min", 0.5}, {"picture_time_max", 0.5},
                                    {"start_importance", 5.0});
        rover_abstraction *a = NULL;
        CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
        rover_learner *l = make(m, ROVER_LEARNER_HIERARCHICAL, ROVER_ACTIONS_PRIMITIVE, a, 3, alpha, 0.0);
        /* initial_q sets H too. */
        CHECK_OK(rover_learner_set(l, "initial_q", 2.0));
        double h[6];
        uint64_t hv[6] = {0};
        CHECK_OK(rover_learner_high(l, h, 6));
        for (int i = 0; i < 6; ++i) assert_true(h[i] == 2.0);
        /* Greedy: picture with no picture yet, leave after one (kept so by the updates: alpha 0.1). */
        double q[1440];
        for (size_t x = 0; x < 360; ++x) {
            const int p = (int)((x / 2) % 3);
            q[4 * x + ROVER_ACTION_LEAVE] = p == 0 ? 2.5 : 3.0;
            q[4 * x + ROVER_ACTION_PICTURE] = p == 0 ? 3.0 : 2.0;
            q[4 * x + ROVER_ACTION_SPECTROMETER] = 2.0;
            q[4 * x + ROVER_ACTION_WAIT] = 2.0;
        }
        CHECK_OK(rover_learner_set_q(l, q, 1440));
        int arrivals = 0;
        check_replay(m, a, l, 1, 0, 2, alpha, q, h, hv, &arrivals);
        /* H changes at arrivals only: one update per site, and untouched where no site began. */
        uint64_t updates = 0;
        int untouched = 0;
        for (int i = 0; i < 6; ++i) {
            updates += hv[i];
            if (hv[i] == 0) {
                assert_true(h[i] == 2.0);
                ++untouched;
            }
        }
        assert_true(updates == (uint64_t)arrivals + 2); /* each day's sites: its arrivals and the start */
        assert_true(arrivals >= 4);
        assert_true(untouched >= 1);
        rover_learner_destroy(l);
        /* Pictures all day (the greedy action of an all-zero table): the day
           never leaves its first site, so H changes once, at the day's end,
           by alpha times the day's return. */
        l = make(m, ROVER_LEARNER_HIERARCHICAL, ROVER_ACTIONS_PRIMITIVE, a, 3, alpha, 0.0);
        double q0[1440] = {0}, h0v[6] = {0};
        uint64_t hv0[6] = {0};
        check_replay(m, a, l, 1, 1, 1, alpha, q0, h0v, hv0, &arrivals);
        assert_int_equal(arrivals, 0);
        int changed = 0;
        for (int i = 0; i < 6; ++i) {
            if (h0v[i] != 0.0) ++changed;
            assert_true(hv0[i] == (i == 0 ? 1u : 0u));
        }
        assert_int_equal(changed, 1);
        assert_true(h0v[0] > 0.0);
        rover_learner_destroy(l);
        rover_abstraction_destroy(a);
        rover_model_destroy(m);
    }
}

/* Determinism for a seed; a rule of its own (not Q-learning's); no H for other algorithms. */
static void test_hierarchical_determinism(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    for (int set = 0; set < 2; ++set) {
        const int actions = set ? ROVER_ACTIONS_PRIMITIVE : ROVER_ACTIONS_MACRO;
        rover_learner *a = make(m, ROVER_LEARNER_HIERARCHICAL, actions, NULL, 9, 0.05, 0.3);
        rover_learner *b = make(m, ROVER_LEARNER_HIERARCHICAL, actions, NULL, 9, 0.05, 0.3);
        rover_learner *c = make(m, ROVER_LEARNER_HIERARCHICAL, actions, NULL, 10, 0.05, 0.3);
        rover_learner *q = make(m, ROVER_LEARNER_Q, actions, NULL, 9, 0.05, 0.3);
        CHECK_OK(rover_learner_run(a, 1500));
        CHECK_OK(rover_learner_run(b, 700));
        CHECK_OK(rover_learner_run(b, 800));
        CHECK_OK(rover_learner_run(c, 1500));
        CHECK_OK(rover_learner_run(q, 1500));
        assert_true(q_hash(a) == q_hash(b));
        assert_true(high_hash(a) == high_hash(b));
        assert_true(q_hash(a) != q_hash(c));
        assert_true(high_hash(a) != high_hash(c));
        assert_true(q_hash(a) != q_hash(q));
        size_t n = 0;
        CHECK_OK(rover_learner_high_count(q, &n));
        assert_int_equal(n, 0);
        double x[6];
        EXPECT_ERROR(rover_learner_high(q, x, 6), ROVER_E_INVALID_ARGUMENT, "high-level");
        EXPECT_ERROR(rover_learner_high(a, x, 5), ROVER_E_INVALID_ARGUMENT, "len");
        rover_learner_destroy(a);
        rover_learner_destroy(b);
        rover_learner_destroy(c);
        rover_learner_destroy(q);
    }
    /* With battery and storage bins, H has time x battery x storage entries (difficulty and importance pooled). */
    rover_abstraction *ab = NULL;
    CHECK_OK(rover_abstraction_create(&ab, m, 4, 3, 2, 3));
    rover_learner *l = make(m, ROVER_LEARNER_HIERARCHICAL, ROVER_ACTIONS_MACRO, ab, 1, 0.05, 0.3);
    size_t n = 0;
    CHECK_OK(rover_learner_high_count(l, &n));
    assert_int_equal(n, 4 * 3 * 2);
    rover_learner_destroy(l);
    rover_abstraction_destroy(ab);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_mc_unchanged),
        cmocka_unit_test(test_rules_by_hand),
        cmocka_unit_test(test_every_visit_differs),
        cmocka_unit_test(test_primitive),
        cmocka_unit_test(test_files),
        cmocka_unit_test(test_settings),
        cmocka_unit_test(test_warm_start),
        cmocka_unit_test(test_hierarchical_by_hand),
        cmocka_unit_test(test_hierarchical_determinism),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
