/*
 * The options-struct calls of ROVER_MDP_1.2: each agrees with the 1.0 call it
 * extends (bit for bit where it should), versions are checked, the new
 * members do what the headers say, and the *_ext loaders report a mismatch
 * through the report struct, leaving rover_last_error() alone.
 */
#include "test_common.h"

#define EPISODES 3000

static rover_model *short_day_model(void) {
    return TEST_MODEL({"day_length", 3.0}, {"picture_time_min", 0.25}, {"picture_time_max", 0.75},
                      {"picture_storage_probability", 0.5}, {"spectrometer_time_min", 0.5},
                      {"spectrometer_time_max", 1.5}, {"spectrometer_success_easy", 0.8},
                      {"spectrometer_success_medium", 0.5}, {"spectrometer_success_hard", 0.2},
                      {"traverse_time_min", 0.25}, {"traverse_time_max", 1.0}, {"battery_initial", 3.0});
}

static void check_summary_eq(const rover_summary *a, const rover_summary *b) {
    assert_int_equal(a->episodes, b->episodes);
    CHECK_DBL_EQ(a->mean, b->mean);
    CHECK_DBL_EQ(a->sd, b->sd);
    CHECK_DBL_EQ(a->se, b->se);
    CHECK_DBL_EQ(a->min, b->min);
    CHECK_DBL_EQ(a->max, b->max);
}

static void options_init_functions(void **state) {
    (void)state;
    rover_evaluate_options e;
    memset(&e, 0xff, sizeof e);
    CHECK_OK(rover_evaluate_options_init(&e, ROVER_EVALUATE_OPTIONS_VERSION));
    rover_evaluate_options e0 = ROVER_EVALUATE_OPTIONS_INIT;
    assert_int_equal(e.version, e0.version);
    assert_int_equal(e.seed, 0);
    assert_int_equal(e.threads, 0);
    assert_null(e.returns);
    assert_int_equal(e.first_episode, 0);

    rover_compare_options c;
    CHECK_OK(rover_compare_options_init(&c, ROVER_COMPARE_OPTIONS_VERSION));
    assert_int_equal(c.kind, ROVER_TTEST_STUDENT);
    CHECK_DBL_EQ(c.confidence, 0.95);

    rover_learner_options l;
    CHECK_OK(rover_learner_options_init(&l, ROVER_LEARNER_OPTIONS_VERSION));
    assert_int_equal(l.algorithm, ROVER_LEARNER_MC);
    assert_int_equal(l.actions, ROVER_ACTIONS_MACRO);
    assert_null(l.abstraction);
    CHECK_DBL_EQ(l.alpha, 0.01);
    CHECK_DBL_EQ(l.epsilon, 0.3);
    CHECK_DBL_EQ(l.initial_q, 0.0);

    rover_batch_options b;
    CHECK_OK(rover_batch_options_init(&b, ROVER_BATCH_OPTIONS_VERSION));
    assert_int_equal(b.mode, ROVER_BATCH_PRIMITIVE);
    assert_int_equal(b.autoreset, ROVER_AUTORESET_NEXT_STEP);
    assert_null(b.abstraction);

    EXPECT_ERROR(rover_evaluate_options_init(NULL, 1), ROVER_E_INVALID_ARGUMENT, "opts");
    EXPECT_ERROR(rover_evaluate_options_init(&e, 0), ROVER_E_INVALID_ARGUMENT, "version 0");
    EXPECT_ERROR(rover_compare_options_init(&c, 99), ROVER_E_INVALID_ARGUMENT, "newer than this library");
    EXPECT_ERROR(rover_learner_options_init(&l, 2), ROVER_E_INVALID_ARGUMENT, "rover_learner_options");
    EXPECT_ERROR(rover_batch_options_init(&b, 7), ROVER_E_INVALID_ARGUMENT, "rover_batch_options");
}

static void evaluate_ext_matches_evaluate(void **state) {
    (void)state;
    rover_model *m = short_day_model();
    rover_policy *p = NULL;
    CHECK_OK(rover_policy_create_threshold(&p, 4));
    rover_summary old, ext;

    /* NULL options: seed 0, one thread per core. */
    CHECK_OK(rover_evaluate(m, p, EPISODES, 0, 0, &old, NULL, 0));
    CHECK_OK(rover_evaluate_ext(m, p, EPISODES, NULL, &ext));
    check_summary_eq(&old, &ext);

    double *r_old = malloc(EPISODES * sizeof *r_old), *r_ext = malloc(EPISODES * sizeof *r_ext);
    assert_non_null(r_old);
    assert_non_null(r_ext);
    CHECK_OK(rover_evaluate(m, p, EPISODES, 17, 2, &old, r_old, EPISODES));
    rover_evaluate_options o = ROVER_EVALUATE_OPTIONS_INIT;
    o.seed = 17;
    o.threads = 1;
    o.returns = r_ext;
    o.returns_len = EPISODES;
    CHECK_OK(rover_evaluate_ext(m, p, EPISODES, &o, &ext));
    check_summary_eq(&old, &ext);
    assert_memory_equal(r_old, r_ext, EPISODES * sizeof *r_old);

    /* A range split in two calls gives every episode's return once. */
    const uint64_t k = 1234;
    o.first_episode = 0;
    o.returns = r_ext;
    CHECK_OK(rover_evaluate_ext(m, p, k, &o, &ext));
    o.first_episode = k;
    o.returns = r_ext + k;
    o.returns_len = EPISODES - k;
    o.threads = 2;
    CHECK_OK(rover_evaluate_ext(m, p, EPISODES - k, &o, &ext));
    assert_memory_equal(r_old, r_ext, EPISODES * sizeof *r_old);
    assert_int_equal(ext.episodes, EPISODES - k);

    /* The first episode moves the range: episodes 1..n differ from 0..n-1 by one shift. */
    o.first_episode = 1;
    o.returns = r_ext;
    o.returns_len = EPISODES - 1;
    CHECK_OK(rover_evaluate_ext(m, p, EPISODES - 1, &o, &ext));
    assert_memory_equal(r_old + 1, r_ext, (EPISODES - 1) * sizeof *r_old);

    /* Errors. */
    o.returns_len = 10;
    EXPECT_ERROR(rover_evaluate_ext(m, p, EPISODES - 1, &o, &ext), ROVER_E_INVALID_ARGUMENT, "returns_len");
    o.returns = NULL;
    o.first_episode = UINT64_MAX - 5;
    EXPECT_ERROR(rover_evaluate_ext(m, p, 10, &o, &ext), ROVER_E_INVALID_ARGUMENT, "first_episode");
    o.first_episode = UINT64_MAX - 10;
    CHECK_OK(rover_evaluate_ext(m, p, 10, &o, &ext));
    o.first_episode = 0;
    o.threads = ROVER_MAX_THREADS + 1;
    EXPECT_ERROR(rover_evaluate_ext(m, p, 10, &o, &ext), ROVER_E_INVALID_ARGUMENT, "threads");
    o.threads = 0;
    o.version = 0;
    EXPECT_ERROR(rover_evaluate_ext(m, p, 10, &o, &ext), ROVER_E_INVALID_ARGUMENT, "version 0");
    o.version = ROVER_EVALUATE_OPTIONS_VERSION + 1;
    EXPECT_ERROR(rover_evaluate_ext(m, p, 10, &o, &ext), ROVER_E_INVALID_ARGUMENT, "newer");
    EXPECT_ERROR(rover_evaluate_ext(m, p, 0, NULL, &ext), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_evaluate_ext(m, p, 10, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "out");

    free(r_old);
    free(r_ext);
    rover_policy_destroy(p);
    rover_model_destroy(m);
}

static void compare_ext(void **state) {
    (void)state;
    rover_model *m = short_day_model();
    rover_policy *a = NULL, *b = NULL;
    CHECK_OK(rover_policy_create_threshold(&a, 3));
    CHECK_OK(rover_policy_create_threshold(&b, 7));
    rover_ttest_result old, ext;
    rover_compare_options o = ROVER_COMPARE_OPTIONS_INIT;
    o.seed = 5;
    o.threads = 2;
    for (int kind = ROVER_TTEST_STUDENT; kind <= ROVER_TTEST_WELCH; ++kind) {
        CHECK_OK(rover_compare(m, a, b, EPISODES, 5, 1, kind, &old));
        o.kind = kind;
        CHECK_OK(rover_compare_ext(m, a, b, EPISODES, &o, &ext));
        assert_memory_equal(&old, &ext, sizeof old);
    }
    o.kind = ROVER_TTEST_STUDENT;
    o.confidence = 0.99;
    CHECK_OK(rover_compare_ext(m, a, b, EPISODES, &o, &ext));
    CHECK_DBL_EQ(ext.confidence, 0.99);
    assert_true(ext.ci_high - ext.ci_low > old.ci_high - old.ci_low);
    CHECK_DBL_EQ(ext.t, old.t);

    /* Paired: both policies on the seed's episodes. */
    o.kind = ROVER_TTEST_PAIRED;
    o.confidence = 0.95;
    CHECK_OK(rover_compare_ext(m, a, b, EPISODES, &o, &ext));
    rover_summary sa, sb;
    CHECK_OK(rover_evaluate(m, a, EPISODES, 5, 1, &sa, NULL, 0));
    CHECK_OK(rover_evaluate(m, b, EPISODES, 5, 1, &sb, NULL, 0));
    check_summary_eq(&ext.a, &sa);
    check_summary_eq(&ext.b, &sb);
    CHECK_NEAR(ext.difference, sa.mean - sb.mean, 1e-9);
    CHECK_DBL_EQ(ext.df, EPISODES - 1.0);
    assert_true(ext.ci_low < ext.difference && ext.difference < ext.ci_high);
    /* The paired statistic from the per-episode differences, recomputed here. */
    double *ra = malloc(EPISODES * sizeof *ra), *rb = malloc(EPISODES * sizeof *rb);
    assert_non_null(ra);
    assert_non_null(rb);
    CHECK_OK(rover_evaluate(m, a, EPISODES, 5, 1, &sa, ra, EPISODES));
    CHECK_OK(rover_evaluate(m, b, EPISODES, 5, 1, &sb, rb, EPISODES));
    double mean = 0.0, m2 = 0.0;
    for (int i = 0; i < EPISODES; ++i) {
        double d = ra[i] - rb[i], delta = d - mean;
        mean += delta / (i + 1);
        m2 += delta * (d - mean);
    }
    double t = mean / (sqrt(m2 / (EPISODES - 1)) / sqrt((double)EPISODES));
    CHECK_REL(ext.t, t, 1e-9);
    rover_ttest_result again;
    o.threads = 1;
    CHECK_OK(rover_compare_ext(m, a, b, EPISODES, &o, &again));
    assert_memory_equal(&ext, &again, sizeof ext);

    /* A policy against itself: every difference is 0. */
    EXPECT_ERROR(rover_compare_ext(m, a, a, EPISODES, &o, &ext), ROVER_E_INVALID_ARGUMENT, "undefined");
    /* The 1.0 call keeps refusing the new kind. */
    EXPECT_ERROR(rover_compare(m, a, b, 100, 0, 1, ROVER_TTEST_PAIRED, &old), ROVER_E_INVALID_ARGUMENT, "kind");
    o.kind = 3;
    EXPECT_ERROR(rover_compare_ext(m, a, b, 100, &o, &ext), ROVER_E_INVALID_ARGUMENT, "kind");
    o.kind = ROVER_TTEST_WELCH;
    o.confidence = 1.0;
    EXPECT_ERROR(rover_compare_ext(m, a, b, 100, &o, &ext), ROVER_E_INVALID_ARGUMENT, "confidence");
    EXPECT_ERROR(rover_compare_ext(m, a, b, 1, NULL, &ext), ROVER_E_INVALID_ARGUMENT, "episodes");
    CHECK_OK(rover_compare_ext(m, a, b, 100, NULL, &ext));
    CHECK_OK(rover_compare(m, a, b, 100, 0, 0, ROVER_TTEST_STUDENT, &old));
    assert_memory_equal(&old, &ext, sizeof old);

    free(ra);
    free(rb);
    rover_policy_destroy(a);
    rover_policy_destroy(b);
    rover_model_destroy(m);
}

static void learner_ext_matches_create(void **state) {
    (void)state;
    rover_model *m = short_day_model();
    rover_abstraction *paper = NULL;
    CHECK_OK(rover_abstraction_create(&paper, m, 6, 1, 1, 1));
    rover_learner *old = NULL, *ext = NULL;
    CHECK_OK(rover_learner_create(&old, m, paper, 42));
    rover_learner_options o = ROVER_LEARNER_OPTIONS_INIT;
    o.seed = 42;
    CHECK_OK(rover_learner_create_ext(&ext, m, &o));
    CHECK_OK(rover_learner_run(old, 2000));
    CHECK_OK(rover_learner_run(ext, 2000));
    size_t n = 0;
    CHECK_OK(rover_learner_state_count(ext, &n));
    assert_int_equal(n, 60);
    double qa[120], qb[120];
    CHECK_OK(rover_learner_q(old, qa, 120));
    CHECK_OK(rover_learner_q(ext, qb, 120));
    assert_memory_equal(qa, qb, sizeof qa);
    rover_learner_destroy(ext);

    /* Settings and a finer abstraction through the options. */
    rover_abstraction *fine = NULL;
    CHECK_OK(rover_abstraction_create(&fine, m, 12, 2, 1, 3));
    o.abstraction = fine;
    o.alpha = 0.05;
    o.epsilon = 0.1;
    o.initial_q = 2.5;
    o.seed = 9;
    CHECK_OK(rover_learner_create_ext(&ext, m, &o));
    CHECK_OK(rover_learner_state_count(ext, &n));
    assert_int_equal(n, 12 * 2 * 3 * 10);
    double v;
    CHECK_OK(rover_learner_get(ext, "alpha", &v));
    CHECK_DBL_EQ(v, 0.05);
    CHECK_OK(rover_learner_get(ext, "epsilon", &v));
    CHECK_DBL_EQ(v, 0.1);
    CHECK_OK(rover_learner_get(ext, "initial_q", &v));
    CHECK_DBL_EQ(v, 2.5);
    rover_learner_options got;
    CHECK_OK(rover_learner_options_init(&got, ROVER_LEARNER_OPTIONS_VERSION));
    CHECK_OK(rover_learner_options_get(ext, &got));
    assert_int_equal(got.seed, 9);
    CHECK_DBL_EQ(got.alpha, 0.05);
    CHECK_DBL_EQ(got.initial_q, 2.5);
    assert_null(got.abstraction);
    rover_learner_destroy(ext);

    /* Errors: nothing is created. */
    ext = NULL;
    o.abstraction = NULL;
    o.alpha = 0.0;
    EXPECT_ERROR(rover_learner_create_ext(&ext, m, &o), ROVER_E_INVALID_ARGUMENT, "alpha");
    o.alpha = 0.01;
    o.epsilon = 1.5;
    EXPECT_ERROR(rover_learner_create_ext(&ext, m, &o), ROVER_E_INVALID_ARGUMENT, "epsilon");
    o.epsilon = 0.3;
    o.initial_q = NAN;
    EXPECT_ERROR(rover_learner_create_ext(&ext, m, &o), ROVER_E_INVALID_ARGUMENT, "initial_q");
    o.initial_q = 0.0;
    o.actions = 5;
    EXPECT_ERROR(rover_learner_create_ext(&ext, m, &o), ROVER_E_INVALID_ARGUMENT, "rover_action_set");
    o.actions = ROVER_ACTIONS_MACRO;
    o.algorithm = 5; /* 1..4: the learners of rover-mdp/learners.h (tests/c/test_learners.c) */
    EXPECT_ERROR(rover_learner_create_ext(&ext, m, &o), ROVER_E_INVALID_ARGUMENT, "algorithm");
    o.algorithm = ROVER_LEARNER_MC;
    o.version = 0;
    EXPECT_ERROR(rover_learner_create_ext(&ext, m, &o), ROVER_E_INVALID_ARGUMENT, "version 0");
    assert_null(ext);
    /* An abstraction for other ranges. */
    rover_model *other = TEST_MODEL({"day_length", 5.0});
    rover_abstraction *foreign = NULL;
    CHECK_OK(rover_abstraction_create(&foreign, other, 6, 1, 1, 1));
    o.version = ROVER_LEARNER_OPTIONS_VERSION;
    o.abstraction = foreign;
    EXPECT_ERROR(rover_learner_create_ext(&ext, m, &o), ROVER_E_MISMATCH, "other ranges");
    /* NULL options: the paper's learner with seed 0. */
    CHECK_OK(rover_learner_create_ext(&ext, m, NULL));
    uint64_t seed = 1;
    CHECK_OK(rover_learner_seed(ext, &seed));
    assert_int_equal(seed, 0);
    rover_learner_destroy(ext);

    rover_abstraction_destroy(foreign);
    rover_model_destroy(other);
    rover_abstraction_destroy(fine);
    rover_abstraction_destroy(paper);
    rover_learner_destroy(old);
    rover_model_destroy(m);
}

/* Leaves a known message in the error channel: a refused call. */
static void plant_error(void) {
    rover_summary s;
    assert_int_not_equal(rover_summarize(NULL, 0, &s), ROVER_OK);
    assert_true(strlen(rover_last_error()) > 0);
}

static void load_ext_reports(void **state) {
    (void)state;
    char dir[512], path[600];
    test_mkdtemp(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/learner.json", dir);
    rover_model *m = short_day_model();
    rover_model *other = short_day_model();
    CHECK_OK(rover_model_set(other, "wait_recharge_rate", 0.25));
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create_ext(&l, m, NULL));
    CHECK_OK(rover_learner_run(l, 200));
    CHECK_OK(rover_learner_save(l, path));

    char before[2048];
    rover_load_report r = ROVER_LOAD_REPORT_INIT;
    rover_policy *p = NULL;
    rover_learner *back = NULL;

    /* Same model: nothing to report, and the error channel untouched. */
    plant_error();
    snprintf(before, sizeof before, "%s", rover_last_error());
    CHECK_OK(rover_policy_load_ext(&p, m, path, 0, &r));
    assert_string_equal(rover_last_error(), before);
    assert_int_equal(r.model_mismatch, 0);
    assert_string_equal(r.message, "");
    assert_int_equal(r.model_fingerprint, test_fingerprint(m));
    assert_int_equal(r.file_fingerprint, test_fingerprint(m));
    rover_policy_destroy(p);
    p = NULL;

    /* Another model: refused without the flag, reported with it. */
    EXPECT_ERROR(rover_policy_load_ext(&p, other, path, 0, &r), ROVER_E_MISMATCH, "fingerprint");
    assert_null(p);
    plant_error();
    snprintf(before, sizeof before, "%s", rover_last_error());
    CHECK_OK(rover_policy_load_ext(&p, other, path, ROVER_LOAD_ALLOW_MODEL_MISMATCH, &r));
    assert_string_equal(rover_last_error(), before);
    assert_int_equal(r.model_mismatch, 1);
    assert_int_equal(r.file_fingerprint, test_fingerprint(m));
    assert_int_equal(r.model_fingerprint, test_fingerprint(other));
    assert_non_null(strstr(r.message, "fingerprint"));
    rover_policy_destroy(p);

    rover_load_report r2 = ROVER_LOAD_REPORT_INIT;
    CHECK_OK(rover_learner_load_ext(&back, other, path, ROVER_LOAD_ALLOW_MODEL_MISMATCH, &r2));
    assert_string_equal(rover_last_error(), before);
    assert_int_equal(r2.model_mismatch, 1);
    assert_int_equal(r2.file_fingerprint, test_fingerprint(m));
    rover_learner_destroy(back);
    back = NULL;
    CHECK_OK(rover_learner_load_ext(&back, m, path, 0, NULL));
    uint64_t episodes = 0;
    CHECK_OK(rover_learner_episodes(back, &episodes));
    assert_int_equal(episodes, 200);
    rover_learner_destroy(back);
    back = NULL;

    /* The 1.0 loader keeps its documented behaviour: the warning in the error channel. */
    CHECK_OK(rover_policy_load(&p, other, path, ROVER_LOAD_ALLOW_MODEL_MISMATCH));
    EXPECT_MESSAGE_HAS("warning");
    rover_policy_destroy(p);
    p = NULL;

    r.version = 0;
    EXPECT_ERROR(rover_policy_load_ext(&p, m, path, 0, &r), ROVER_E_INVALID_ARGUMENT, "rover_load_report");
    r.version = 2;
    EXPECT_ERROR(rover_learner_load_ext(&back, m, path, 0, &r), ROVER_E_INVALID_ARGUMENT, "newer");
    r.version = ROVER_LOAD_REPORT_VERSION;
    EXPECT_ERROR(rover_policy_load_ext(&p, m, path, 4, &r), ROVER_E_INVALID_ARGUMENT, "flags");
    assert_null(p);
    assert_null(back);

    rover_learner_destroy(l);
    rover_model_destroy(other);
    rover_model_destroy(m);
    test_rmdir(dir);
}

#define NB 4

static void batch_ext(void **state) {
    (void)state;
    rover_model *m = short_day_model();
    rover_abstraction *abs = NULL;
    CHECK_OK(rover_abstraction_create(&abs, m, 6, 1, 1, 1));
    rover_batch *old = NULL, *next = NULL, *same = NULL;
    CHECK_OK(rover_batch_create(&old, m, abs, NB, ROVER_BATCH_CHOICE));
    rover_batch_options o = ROVER_BATCH_OPTIONS_INIT;
    o.mode = ROVER_BATCH_CHOICE;
    o.abstraction = abs;
    CHECK_OK(rover_batch_create_ext(&next, m, NB, &o));
    o.autoreset = ROVER_AUTORESET_SAME_STEP;
    CHECK_OK(rover_batch_create_ext(&same, m, NB, &o));
    CHECK_OK(rover_batch_reset(old, 3, NULL, 0, NULL, 0));
    CHECK_OK(rover_batch_reset(next, 3, NULL, 0, NULL, 0));
    CHECK_OK(rover_batch_reset(same, 3, NULL, 0, NULL, 0));

    int32_t actions[NB];
    double obs_o[NB * ROVER_OBS_SIZE], obs_n[NB * ROVER_OBS_SIZE], obs_s[NB * ROVER_OBS_SIZE];
    double fin_n[NB * ROVER_OBS_SIZE], fin_s[NB * ROVER_OBS_SIZE];
    double rew_o[NB], rew_n[NB], rew_s[NB], ret_o[NB], ret_n[NB], ret_s[NB];
    uint8_t term_o[NB], term_n[NB], term_s[NB];
    int64_t abs_o[NB], abs_n[NB], abs_s[NB];
    rover_batch_step_args a = ROVER_BATCH_STEP_ARGS_INIT;
    a.actions = actions;
    a.n = NB;
    a.abstract_states = abs_n;
    a.rewards = rew_n;
    a.terminated = term_n;
    a.episode_returns = ret_n;
    a.obs = obs_n;
    a.final_obs = fin_n;
    rover_batch_step_args s = a;
    s.obs = obs_s;
    s.abstract_states = abs_s;
    s.rewards = rew_s;
    s.terminated = term_s;
    s.episode_returns = ret_s;
    s.final_obs = fin_s;

    /* Next step through the struct: the outputs of rover_batch_step(). */
    int finished = 0;
    uint64_t rng = 11;
    for (int step = 0; step < 400; ++step) {
        for (int i = 0; i < NB; ++i) actions[i] = (int32_t)(test_rand(&rng) % 2);
        CHECK_OK(rover_batch_step(old, actions, NB, obs_o, abs_o, rew_o, term_o, ret_o));
        CHECK_OK(rover_batch_step_ext(next, &a));
        assert_memory_equal(obs_o, obs_n, sizeof obs_o);
        assert_memory_equal(abs_o, abs_n, sizeof abs_o);
        assert_memory_equal(rew_o, rew_n, sizeof rew_o);
        assert_memory_equal(term_o, term_n, sizeof term_o);
        assert_memory_equal(ret_o, ret_n, sizeof ret_o);
        for (int i = 0; i < NB; ++i) {
            if (term_n[i]) assert_memory_equal(fin_n + i * ROVER_OBS_SIZE, obs_n + i * ROVER_OBS_SIZE,
                                               ROVER_OBS_SIZE * sizeof(double));
        }
    }

    /* Same step against one simulator per environment, reset by hand the
       moment its day ends: no idle reset step, the final observation kept. */
    rover_sim *sims[NB];
    for (int i = 0; i < NB; ++i) {
        CHECK_OK(rover_sim_create(&sims[i], m, 0));
        CHECK_OK(rover_sim_reset(sims[i], 3 + (uint64_t)i, 0));
    }
    uint64_t episode[NB] = {0};
    for (int step = 0; step < 400; ++step) {
        for (int i = 0; i < NB; ++i) actions[i] = (int32_t)(test_rand(&rng) % 2);
        CHECK_OK(rover_batch_step_ext(same, &s));
        for (int i = 0; i < NB; ++i) {
            double r = 0.0, total = 0.0;
            int done = 0;
            CHECK_OK(rover_sim_decide(sims[i], actions[i], &r, &done));
            CHECK_OK(rover_sim_total_reward(sims[i], &total));
            CHECK_DBL_EQ(rew_s[i], r);
            assert_int_equal(term_s[i], done);
            CHECK_DBL_EQ(ret_s[i], total);
            double o_ref[ROVER_OBS_SIZE];
            if (done) {
                CHECK_OK(rover_sim_observe(sims[i], o_ref, ROVER_OBS_SIZE));
                assert_memory_equal(fin_s + i * ROVER_OBS_SIZE, o_ref, sizeof o_ref);
                CHECK_OK(rover_sim_reset(sims[i], 3 + (uint64_t)i, ++episode[i]));
                ++finished;
            }
            CHECK_OK(rover_sim_observe(sims[i], o_ref, ROVER_OBS_SIZE));
            assert_memory_equal(obs_s + i * ROVER_OBS_SIZE, o_ref, sizeof o_ref);
            size_t idx = 0;
            CHECK_OK(rover_abstraction_index(abs, o_ref, ROVER_OBS_SIZE, &idx));
            assert_int_equal((size_t)abs_s[i], idx);
        }
    }
    assert_true(finished > 20);

    /* Errors. */
    rover_batch *bad = NULL;
    o.autoreset = 2;
    EXPECT_ERROR(rover_batch_create_ext(&bad, m, NB, &o), ROVER_E_INVALID_ARGUMENT, "autoreset");
    o.autoreset = ROVER_AUTORESET_NEXT_STEP;
    o.mode = 9;
    EXPECT_ERROR(rover_batch_create_ext(&bad, m, NB, &o), ROVER_E_INVALID_ARGUMENT, "mode");
    EXPECT_ERROR(rover_batch_create_ext(&bad, m, 0, NULL), ROVER_E_INVALID_ARGUMENT, "n = 0");
    assert_null(bad);
    CHECK_OK(rover_batch_create_ext(&bad, m, 2, NULL));
    s.n = 2;
    EXPECT_ERROR(rover_batch_step_ext(bad, &s), ROVER_E_STATE, "reset");
    CHECK_OK(rover_batch_reset(bad, 0, NULL, 0, NULL, 0));
    EXPECT_ERROR(rover_batch_step_ext(bad, &s), ROVER_E_INVALID_ARGUMENT, "no abstraction");
    s.abstract_states = NULL;
    actions[1] = 4;
    EXPECT_ERROR(rover_batch_step_ext(bad, &s), ROVER_E_INVALID_ARGUMENT, "actions[1]");
    actions[1] = 3;
    s.version = 0;
    EXPECT_ERROR(rover_batch_step_ext(bad, &s), ROVER_E_INVALID_ARGUMENT, "rover_batch_step_args");
    s.version = ROVER_BATCH_STEP_ARGS_VERSION;
    CHECK_OK(rover_batch_step_ext(bad, &s));
    EXPECT_ERROR(rover_batch_step_ext(bad, NULL), ROVER_E_INVALID_ARGUMENT, "args");
    rover_batch_destroy(bad);

    for (int i = 0; i < NB; ++i) rover_sim_destroy(sims[i]);
    rover_batch_destroy(old);
    rover_batch_destroy(next);
    rover_batch_destroy(same);
    rover_abstraction_destroy(abs);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(options_init_functions),
        cmocka_unit_test(evaluate_ext_matches_evaluate),
        cmocka_unit_test(compare_ext),
        cmocka_unit_test(learner_ext_matches_create),
        cmocka_unit_test(load_ext_reports),
        cmocka_unit_test(batch_ext),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
