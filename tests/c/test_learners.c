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

static const int kAlgorithms[] = {ROVER_LEARNER_MC, ROVER_LEARNER_MC_EVERY, ROVER_LEARNER_Q, ROVER_LEARNER_SARSA};

static rover_learner *make(const rover_model *m, int algorithm, int actions, const rover_abstraction *a,
                           uint64_t seed, double alpha, double epsilon) {
    rover_learner_options o;
    CHECK_OK(rover_learner_options_init(&o, ROVER_LEARNER_OPTIONS_VERSION));
    o.algorithm = algorithm;
    o.actions = actions;
    o.abstraction = a;
    o.seed = seed;
    o.alpha = alpha;
    o.epsilon = epsilon;
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create_ext(&l, m, &o));
    return l;
}

static size_t values_of(const rover_learner *l) {
    size_t s = 0, a = 0;
    CHECK_OK(rover_learner_state_count(l, &s));
    CHECK_OK(rover_learner_action_count(l, &a));
    return s * a;
}

static double *q_of(const rover_learner *l) {
    size_t n = values_of(l);
    double *q = malloc(n * sizeof *q);
    assert_non_null(q);
    CHECK_OK(rover_learner_q(l, q, n));
    return q;
}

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

static void test_names(void **state) {
    (void)state;
    const char *names[] = {"mc", "mc-every", "q", "sarsa"};
    for (int i = 0; i < 4; ++i) {
        const char *n = NULL;
        int back = -1;
        CHECK_OK(rover_learner_algorithm_name(kAlgorithms[i], &n));
        assert_string_equal(n, names[i]);
        CHECK_OK(rover_learner_algorithm_parse(n, &back));
        assert_int_equal(back, kAlgorithms[i]);
    }
    const char *n = NULL;
    int back = -1;
    EXPECT_ERROR(rover_learner_algorithm_name(4, &n), ROVER_E_INVALID_ARGUMENT, "algorithm");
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
    for (int i = 0; i < 4; ++i) {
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
    CHECK_OK(rover_learner_run(back, more));
    assert_true(q_hash(back) == q_hash(whole));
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
    for (int i = 0; i < 4; ++i) {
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
    /* Binary (version 4): 1000 time bins x 10 = 10,000 states, 240,000 primitive values. */
    rover_abstraction *big = NULL;
    CHECK_OK(rover_abstraction_create(&big, m, 1000, 1, 1, 1));
    snprintf(path, sizeof path, "%s/l.bin", dir);
    round_trip(m, big, ROVER_LEARNER_SARSA, ROVER_ACTIONS_PRIMITIVE, 50, 50, path);
    text = test_read_file(path, NULL);
    assert_true((unsigned char)text[0] == 0x89);
    assert_non_null(strstr(text + 12, "\"version\": 4"));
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
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
