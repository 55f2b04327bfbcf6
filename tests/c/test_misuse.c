/*
 * Misuse of the API (docs/c-api.md, docs/hardening.md): NULL handles and pointers for every
 * function, wrong sizes, bad counts, non-finite values, invalid actions,
 * finished episodes, destroy(NULL), and destruction in any order. Each call
 * must return its documented status with a message naming the function and,
 * for NULL pointers, the argument.
 */
#include "test_common.h"

/* A NULL pointer argument: ROVER_E_INVALID_ARGUMENT, the function and the argument named. */
#define NULL_ARG(expr, function, argument)                              \
    do {                                                                \
        EXPECT_ERROR(expr, ROVER_E_INVALID_ARGUMENT, function);         \
        EXPECT_MESSAGE_HAS("'" argument "'");                           \
    } while (0)

static int leave_fn(const double *obs, size_t len, size_t s, void *u) {
    (void)obs;
    (void)len;
    (void)s;
    (void)u;
    return ROVER_CHOICE_LEAVE;
}

static int bad_fn(const double *obs, size_t len, size_t s, void *u) {
    (void)obs;
    (void)len;
    (void)s;
    (void)u;
    return 5;
}

static int progress_fn(uint64_t d, uint64_t t, double m, double e, void *u) {
    (void)d;
    (void)t;
    (void)m;
    (void)e;
    (void)u;
    return 0;
}

typedef struct fixture {
    rover_model *m;
    rover_abstraction *a;
    rover_sim *sim;
    rover_policy *th, *tab;
    rover_learner *l;
    rover_batch *b;
    char dir[4096];
    char path[4300];
} fixture;

static int setup(void **state) {
    fixture *f = calloc(1, sizeof *f);
    f->m = test_model();
    CHECK_OK(rover_abstraction_create(&f->a, f->m, 6, 1, 1, 1));
    CHECK_OK(rover_sim_create(&f->sim, f->m, 1));
    CHECK_OK(rover_policy_create_threshold(&f->th, 4));
    int32_t table[60] = {0};
    CHECK_OK(rover_policy_create_tabular(&f->tab, f->a, table, 60));
    CHECK_OK(rover_learner_create(&f->l, f->m, f->a, 1));
    CHECK_OK(rover_batch_create(&f->b, f->m, f->a, 3, ROVER_BATCH_PRIMITIVE));
    test_mkdtemp(f->dir, sizeof f->dir);
    snprintf(f->path, sizeof f->path, "%s/x.json", f->dir);
    *state = f;
    return 0;
}

static int teardown(void **state) {
    fixture *f = *state;
    rover_batch_destroy(f->b);
    rover_learner_destroy(f->l);
    rover_policy_destroy(f->tab);
    rover_policy_destroy(f->th);
    rover_sim_destroy(f->sim);
    rover_abstraction_destroy(f->a);
    rover_model_destroy(f->m);
    test_rmdir(f->dir);
    free(f);
    return 0;
}

static void null_model_functions(void **state) {
    fixture *f = *state;
    rover_model *out = (rover_model *)&out;
    double v = 0;
    uint64_t fp = 0;
    size_t need = 0;
    char buf[16];
    NULL_ARG(rover_model_create(NULL), "rover_model_create", "out");
    NULL_ARG(rover_model_create_from_json(NULL, "{}", 2), "rover_model_create_from_json", "out");
    NULL_ARG(rover_model_create_from_json(&out, NULL, 2), "rover_model_create_from_json", "json");
    NULL_ARG(rover_model_create_from_file(NULL, f->path), "rover_model_create_from_file", "out");
    NULL_ARG(rover_model_create_from_file(&out, NULL), "rover_model_create_from_file", "path");
    NULL_ARG(rover_model_clone(NULL, f->m), "rover_model_clone", "out");
    NULL_ARG(rover_model_clone(&out, NULL), "rover_model_clone", "model");
    assert_true(out == (rover_model *)&out);
    NULL_ARG(rover_model_set(NULL, "day_length", 12), "rover_model_set", "model");
    NULL_ARG(rover_model_set(f->m, NULL, 12), "rover_model_set", "name");
    NULL_ARG(rover_model_get(NULL, "day_length", &v), "rover_model_get", "model");
    NULL_ARG(rover_model_get(f->m, NULL, &v), "rover_model_get", "name");
    NULL_ARG(rover_model_get(f->m, "day_length", NULL), "rover_model_get", "out");
    NULL_ARG(rover_model_to_json(NULL, buf, sizeof buf, &need), "rover_model_to_json", "model");
    NULL_ARG(rover_model_to_json(f->m, NULL, 0, NULL), "rover_model_to_json", "buf");
    NULL_ARG(rover_model_save(NULL, f->path), "rover_model_save", "model");
    NULL_ARG(rover_model_save(f->m, NULL), "rover_model_save", "path");
    NULL_ARG(rover_model_fingerprint(NULL, &fp), "rover_model_fingerprint", "model");
    NULL_ARG(rover_model_fingerprint(f->m, NULL), "rover_model_fingerprint", "out");
    /* param_info takes NULL for every output. */
    CHECK_OK(rover_model_param_info(0, NULL, NULL, NULL, NULL, NULL));
}

static void null_sim_functions(void **state) {
    fixture *f = *state;
    rover_sim *out = (rover_sim *)&out;
    double obs[ROVER_OBS_SIZE], r;
    int d;
    uint64_t n;
    uint32_t steps;
    NULL_ARG(rover_sim_create(NULL, f->m, 1), "rover_sim_create", "out");
    NULL_ARG(rover_sim_create(&out, NULL, 1), "rover_sim_create", "model");
    assert_true(out == (rover_sim *)&out);
    NULL_ARG(rover_sim_reset(NULL, 1, 0), "rover_sim_reset", "sim");
    NULL_ARG(rover_sim_reset_next(NULL), "rover_sim_reset_next", "sim");
    NULL_ARG(rover_sim_step(NULL, ROVER_ACTION_WAIT, &r, &d), "rover_sim_step", "sim");
    NULL_ARG(rover_sim_investigate(NULL, &r, &d, &steps), "rover_sim_investigate", "sim");
    NULL_ARG(rover_sim_decide(NULL, ROVER_CHOICE_LEAVE, &r, &d), "rover_sim_decide", "sim");
    NULL_ARG(rover_sim_observe(NULL, obs, ROVER_OBS_SIZE), "rover_sim_observe", "sim");
    NULL_ARG(rover_sim_observe(f->sim, NULL, ROVER_OBS_SIZE), "rover_sim_observe", "out");
    NULL_ARG(rover_sim_step_observe(NULL, ROVER_ACTION_WAIT, &r, &d, obs, ROVER_OBS_SIZE), "rover_sim_step_observe",
             "sim");
    NULL_ARG(rover_sim_step_observe(f->sim, ROVER_ACTION_WAIT, &r, &d, NULL, ROVER_OBS_SIZE),
             "rover_sim_step_observe", "obs");
    NULL_ARG(rover_sim_is_done(NULL, &d), "rover_sim_is_done", "sim");
    NULL_ARG(rover_sim_is_done(f->sim, NULL), "rover_sim_is_done", "out");
    NULL_ARG(rover_sim_total_reward(NULL, &r), "rover_sim_total_reward", "sim");
    NULL_ARG(rover_sim_total_reward(f->sim, NULL), "rover_sim_total_reward", "out");
    NULL_ARG(rover_sim_step_count(NULL, &n), "rover_sim_step_count", "sim");
    NULL_ARG(rover_sim_step_count(f->sim, NULL), "rover_sim_step_count", "out");
}

static void null_policy_functions(void **state) {
    fixture *f = *state;
    rover_abstraction *aout = (rover_abstraction *)&aout;
    rover_policy *pout = (rover_policy *)&pout;
    size_t n;
    uint32_t bins[4];
    double obs[ROVER_OBS_SIZE] = {12, 10, 4, 0, 5, 0, 0};
    int32_t table[60] = {0};
    int k;
    NULL_ARG(rover_abstraction_create(NULL, f->m, 6, 1, 1, 1), "rover_abstraction_create", "out");
    NULL_ARG(rover_abstraction_create(&aout, NULL, 6, 1, 1, 1), "rover_abstraction_create", "model");
    assert_true(aout == (rover_abstraction *)&aout);
    NULL_ARG(rover_abstraction_state_count(NULL, &n), "rover_abstraction_state_count", "abstraction");
    NULL_ARG(rover_abstraction_state_count(f->a, NULL), "rover_abstraction_state_count", "out");
    NULL_ARG(rover_abstraction_bins(NULL, bins), "rover_abstraction_bins", "abstraction");
    NULL_ARG(rover_abstraction_bins(f->a, NULL), "rover_abstraction_bins", "bins");
    NULL_ARG(rover_abstraction_index(NULL, obs, ROVER_OBS_SIZE, &n), "rover_abstraction_index", "abstraction");
    NULL_ARG(rover_abstraction_index(f->a, NULL, ROVER_OBS_SIZE, &n), "rover_abstraction_index", "obs");
    NULL_ARG(rover_abstraction_index(f->a, obs, ROVER_OBS_SIZE, NULL), "rover_abstraction_index", "out");
    NULL_ARG(rover_abstraction_index_sim(NULL, f->sim, &n), "rover_abstraction_index_sim", "abstraction");
    NULL_ARG(rover_abstraction_index_sim(f->a, NULL, &n), "rover_abstraction_index_sim", "sim");
    NULL_ARG(rover_abstraction_index_sim(f->a, f->sim, NULL), "rover_abstraction_index_sim", "out");

    NULL_ARG(rover_policy_create_threshold(NULL, 3), "rover_policy_create_threshold", "out");
    NULL_ARG(rover_policy_create_tabular(NULL, f->a, table, 60), "rover_policy_create_tabular", "out");
    NULL_ARG(rover_policy_create_tabular(&pout, NULL, table, 60), "rover_policy_create_tabular", "abstraction");
    NULL_ARG(rover_policy_create_tabular(&pout, f->a, NULL, 60), "rover_policy_create_tabular", "choices");
    NULL_ARG(rover_policy_create_callback(NULL, f->a, leave_fn, NULL), "rover_policy_create_callback", "out");
    NULL_ARG(rover_policy_create_callback(&pout, NULL, leave_fn, NULL), "rover_policy_create_callback",
             "abstraction");
    NULL_ARG(rover_policy_create_callback(&pout, f->a, NULL, NULL), "rover_policy_create_callback", "fn");
    assert_true(pout == (rover_policy *)&pout);
    NULL_ARG(rover_policy_kind_get(NULL, &k), "rover_policy_kind_get", "policy");
    NULL_ARG(rover_policy_kind_get(f->th, NULL), "rover_policy_kind_get", "out");
    NULL_ARG(rover_policy_choose(NULL, f->sim, &k), "rover_policy_choose", "policy");
    NULL_ARG(rover_policy_choose(f->th, NULL, &k), "rover_policy_choose", "sim");
    NULL_ARG(rover_policy_choose(f->th, f->sim, NULL), "rover_policy_choose", "out");
    NULL_ARG(rover_policy_state_count(NULL, &n), "rover_policy_state_count", "policy");
    NULL_ARG(rover_policy_state_count(f->tab, NULL), "rover_policy_state_count", "out");
    NULL_ARG(rover_policy_table(NULL, table, 60), "rover_policy_table", "policy");
    NULL_ARG(rover_policy_table(f->tab, NULL, 60), "rover_policy_table", "out");
    NULL_ARG(rover_policy_thresholds(NULL, table, 6, &n), "rover_policy_thresholds", "policy");
    NULL_ARG(rover_policy_thresholds(f->tab, NULL, 6, &n), "rover_policy_thresholds", "out");
    NULL_ARG(rover_policy_abstraction(NULL, &aout), "rover_policy_abstraction", "policy");
    NULL_ARG(rover_policy_abstraction(f->tab, NULL), "rover_policy_abstraction", "out");
    NULL_ARG(rover_policy_save(NULL, f->m, f->path), "rover_policy_save", "policy");
    NULL_ARG(rover_policy_save(f->th, NULL, f->path), "rover_policy_save", "model");
    NULL_ARG(rover_policy_save(f->th, f->m, NULL), "rover_policy_save", "path");
    CHECK_OK(rover_policy_save(f->th, f->m, f->path));
    NULL_ARG(rover_policy_load(NULL, f->m, f->path, 0), "rover_policy_load", "out");
    NULL_ARG(rover_policy_load(&pout, NULL, f->path, 0), "rover_policy_load", "model");
    NULL_ARG(rover_policy_load(&pout, f->m, NULL, 0), "rover_policy_load", "path");
    assert_true(pout == (rover_policy *)&pout);
}

static void null_evaluate_and_stats_functions(void **state) {
    fixture *f = *state;
    rover_summary s, s2;
    rover_ttest_result r;
    const double x[] = {1, 2, 4}, y[] = {2, 3, 7};
    double lo, hi, p;
    CHECK_OK(rover_summarize(x, 3, &s));
    CHECK_OK(rover_summarize(y, 3, &s2));
    NULL_ARG(rover_evaluate(NULL, f->th, 10, 1, 1, &s, NULL, 0), "rover_evaluate", "model");
    NULL_ARG(rover_evaluate(f->m, NULL, 10, 1, 1, &s, NULL, 0), "rover_evaluate", "policy");
    NULL_ARG(rover_evaluate(f->m, f->th, 10, 1, 1, NULL, NULL, 0), "rover_evaluate", "out");
    NULL_ARG(rover_summarize(NULL, 3, &s), "rover_summarize", "values");
    NULL_ARG(rover_summarize(x, 3, NULL), "rover_summarize", "out");
    NULL_ARG(rover_ttest_summary(NULL, &s2, 0, 0.95, &r), "rover_ttest_summary", "a");
    NULL_ARG(rover_ttest_summary(&s, NULL, 0, 0.95, &r), "rover_ttest_summary", "b");
    NULL_ARG(rover_ttest_summary(&s, &s2, 0, 0.95, NULL), "rover_ttest_summary", "out");
    NULL_ARG(rover_ttest(NULL, 3, y, 3, 0, 0.95, &r), "rover_ttest", "a");
    NULL_ARG(rover_ttest(x, 3, NULL, 3, 0, 0.95, &r), "rover_ttest", "b");
    NULL_ARG(rover_ttest(x, 3, y, 3, 0, 0.95, NULL), "rover_ttest", "out");
    NULL_ARG(rover_mean_ci(NULL, 0.9, &lo, &hi), "rover_mean_ci", "s");
    NULL_ARG(rover_mean_ci(&s, 0.9, NULL, &hi), "rover_mean_ci", "low");
    NULL_ARG(rover_mean_ci(&s, 0.9, &lo, NULL), "rover_mean_ci", "high");
    NULL_ARG(rover_t_two_sided_p(1.0, 2.0, NULL), "rover_t_two_sided_p", "out");
    (void)p;
    NULL_ARG(rover_compare(NULL, f->th, f->th, 10, 1, 1, 0, &r), "rover_compare", "model");
    NULL_ARG(rover_compare(f->m, NULL, f->th, 10, 1, 1, 0, &r), "rover_compare", "a");
    NULL_ARG(rover_compare(f->m, f->th, NULL, 10, 1, 1, 0, &r), "rover_compare", "b");
    NULL_ARG(rover_compare(f->m, f->th, f->th, 10, 1, 1, 0, NULL), "rover_compare", "out");
}

static void null_learner_and_batch_functions(void **state) {
    fixture *f = *state;
    rover_learner *lout = (rover_learner *)&lout;
    rover_policy *pout = (rover_policy *)&pout;
    rover_batch *bout = (rover_batch *)&bout;
    double v, q[120] = {0};
    uint64_t n, visits[120];
    size_t sn;
    NULL_ARG(rover_learner_create(NULL, f->m, f->a, 1), "rover_learner_create", "out");
    NULL_ARG(rover_learner_create(&lout, NULL, f->a, 1), "rover_learner_create", "model");
    NULL_ARG(rover_learner_create(&lout, f->m, NULL, 1), "rover_learner_create", "abstraction");
    NULL_ARG(rover_learner_set(NULL, "alpha", 0.1), "rover_learner_set", "learner");
    NULL_ARG(rover_learner_set(f->l, NULL, 0.1), "rover_learner_set", "name");
    NULL_ARG(rover_learner_get(NULL, "alpha", &v), "rover_learner_get", "learner");
    NULL_ARG(rover_learner_get(f->l, NULL, &v), "rover_learner_get", "name");
    NULL_ARG(rover_learner_get(f->l, "alpha", NULL), "rover_learner_get", "out");
    NULL_ARG(rover_learner_set_progress(NULL, progress_fn, 10, 0, NULL), "rover_learner_set_progress", "learner");
    NULL_ARG(rover_learner_run(NULL, 10), "rover_learner_run", "learner");
    NULL_ARG(rover_learner_episodes(NULL, &n), "rover_learner_episodes", "learner");
    NULL_ARG(rover_learner_episodes(f->l, NULL), "rover_learner_episodes", "out");
    NULL_ARG(rover_learner_state_count(NULL, &sn), "rover_learner_state_count", "learner");
    NULL_ARG(rover_learner_state_count(f->l, NULL), "rover_learner_state_count", "out");
    rover_abstraction *aout = (rover_abstraction *)&aout;
    NULL_ARG(rover_learner_abstraction(NULL, &aout), "rover_learner_abstraction", "learner");
    NULL_ARG(rover_learner_abstraction(f->l, NULL), "rover_learner_abstraction", "out");
    assert_true(aout == (rover_abstraction *)&aout);
    NULL_ARG(rover_learner_seed(NULL, &n), "rover_learner_seed", "learner");
    NULL_ARG(rover_learner_seed(f->l, NULL), "rover_learner_seed", "out");
    NULL_ARG(rover_learner_q(NULL, q, 120), "rover_learner_q", "learner");
    NULL_ARG(rover_learner_q(f->l, NULL, 120), "rover_learner_q", "out");
    NULL_ARG(rover_learner_set_q(NULL, q, 120), "rover_learner_set_q", "learner");
    NULL_ARG(rover_learner_set_q(f->l, NULL, 120), "rover_learner_set_q", "q");
    NULL_ARG(rover_learner_visits(NULL, visits, 120), "rover_learner_visits", "learner");
    NULL_ARG(rover_learner_visits(f->l, NULL, 120), "rover_learner_visits", "out");
    NULL_ARG(rover_learner_policy(NULL, &pout), "rover_learner_policy", "learner");
    NULL_ARG(rover_learner_policy(f->l, NULL), "rover_learner_policy", "out");
    NULL_ARG(rover_learner_save(NULL, f->path), "rover_learner_save", "learner");
    NULL_ARG(rover_learner_save(f->l, NULL), "rover_learner_save", "path");
    CHECK_OK(rover_learner_save(f->l, f->path));
    NULL_ARG(rover_learner_load(NULL, f->m, f->path, 0), "rover_learner_load", "out");
    NULL_ARG(rover_learner_load(&lout, NULL, f->path, 0), "rover_learner_load", "model");
    NULL_ARG(rover_learner_load(&lout, f->m, NULL, 0), "rover_learner_load", "path");
    assert_true(lout == (rover_learner *)&lout);
    assert_true(pout == (rover_policy *)&pout);

    double obs[3 * ROVER_OBS_SIZE];
    int32_t actions[3] = {0, 1, 3};
    NULL_ARG(rover_batch_create(NULL, f->m, NULL, 3, 0), "rover_batch_create", "out");
    NULL_ARG(rover_batch_create(&bout, NULL, NULL, 3, 0), "rover_batch_create", "model");
    assert_true(bout == (rover_batch *)&bout);
    NULL_ARG(rover_batch_size(NULL, &sn), "rover_batch_size", "batch");
    NULL_ARG(rover_batch_size(f->b, NULL), "rover_batch_size", "out");
    NULL_ARG(rover_batch_reset(NULL, 1, obs, 3 * ROVER_OBS_SIZE, NULL, 0), "rover_batch_reset", "batch");
    CHECK_OK(rover_batch_reset(f->b, 1, obs, 3 * ROVER_OBS_SIZE, NULL, 0));
    NULL_ARG(rover_batch_step(NULL, actions, 3, obs, NULL, NULL, NULL, NULL), "rover_batch_step", "batch");
    NULL_ARG(rover_batch_step(f->b, NULL, 3, obs, NULL, NULL, NULL, NULL), "rover_batch_step", "actions");
}

static void wrong_sizes(void **state) {
    fixture *f = *state;
    double obs[ROVER_OBS_SIZE];
    CHECK_OK(rover_sim_observe(f->sim, obs, ROVER_OBS_SIZE));
    double q[120];
    uint64_t v[120];
    int32_t t[60];
    size_t n;
    char buf[8];
    size_t need;
    rover_summary s;
    double ret[10];
    EXPECT_ERROR(rover_sim_observe(f->sim, obs, ROVER_OBS_SIZE - 1), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_sim_step_observe(f->sim, ROVER_ACTION_WAIT, NULL, NULL, obs, ROVER_OBS_SIZE - 1),
                 ROVER_E_INVALID_ARGUMENT, "obs_len");
    EXPECT_ERROR(rover_abstraction_index(f->a, obs, 0, &n), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_learner_q(f->l, q, 119), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_learner_visits(f->l, v, 0), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_learner_set_q(f->l, q, 121), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_policy_table(f->tab, t, 59), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_policy_thresholds(f->tab, t, 5, &n), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_policy_thresholds(f->th, t, 0, &n), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_policy_create_tabular(&f->th, f->a, t, 61), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_model_to_json(f->m, buf, sizeof buf, &need), ROVER_E_INVALID_ARGUMENT, "rover_model_to_json");
    EXPECT_ERROR(rover_evaluate(f->m, f->th, 11, 1, 1, &s, ret, 10), ROVER_E_INVALID_ARGUMENT, "returns_len");
    double bobs[3 * ROVER_OBS_SIZE];
    int64_t babs[3];
    EXPECT_ERROR(rover_batch_reset(f->b, 1, bobs, 3 * ROVER_OBS_SIZE - 1, NULL, 0), ROVER_E_INVALID_ARGUMENT, "obs");
    EXPECT_ERROR(rover_batch_reset(f->b, 1, NULL, 0, babs, 2), ROVER_E_INVALID_ARGUMENT, "abstract_states");
    CHECK_OK(rover_batch_reset(f->b, 1, NULL, 0, NULL, 0));
    int32_t actions[4] = {0, 0, 0, 0};
    EXPECT_ERROR(rover_batch_step(f->b, actions, 4, NULL, NULL, NULL, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "n");
    EXPECT_ERROR(rover_batch_step(f->b, actions, 0, NULL, NULL, NULL, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "n");
}

static void bad_counts(void **state) {
    fixture *f = *state;
    rover_summary s;
    rover_ttest_result r;
    const double x[] = {1, 2, 3};
    EXPECT_ERROR(rover_evaluate(f->m, f->th, 0, 1, 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_evaluate(f->m, f->th, ROVER_MAX_EPISODES + 1, 1, 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT,
                 "episodes");
    EXPECT_ERROR(rover_evaluate(f->m, f->th, (uint64_t)-1, 1, 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_evaluate(f->m, f->th, 10, 1, ROVER_MAX_THREADS + 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT,
                 "threads");
    EXPECT_ERROR(rover_evaluate(f->m, f->th, 10, 1, (uint32_t)-1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT, "threads");
    EXPECT_ERROR(rover_compare(f->m, f->th, f->th, 0, 1, 1, 0, &r), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_compare(f->m, f->th, f->th, 1, 1, 1, 0, &r), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_compare(f->m, f->th, f->th, ROVER_MAX_EPISODES + 1, 1, 1, 0, &r), ROVER_E_INVALID_ARGUMENT,
                 "episodes");
    EXPECT_ERROR(rover_compare(f->m, f->th, f->th, 10, 1, ROVER_MAX_THREADS + 1, 0, &r), ROVER_E_INVALID_ARGUMENT,
                 "threads");
    EXPECT_ERROR(rover_learner_run(f->l, 0), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_learner_run(f->l, ROVER_MAX_EPISODES + 1), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_learner_set_progress(f->l, progress_fn, 0, 0, NULL), ROVER_E_INVALID_ARGUMENT, "every");
    EXPECT_ERROR(rover_learner_set_progress(f->l, progress_fn, 1, ROVER_MAX_EPISODES + 1, NULL),
                 ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_summarize(x, 0, &s), ROVER_E_INVALID_ARGUMENT, "n");
    EXPECT_ERROR(rover_ttest(x, 1, x, 3, 0, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "2");
    rover_batch *b = (rover_batch *)&b;
    EXPECT_ERROR(rover_batch_create(&b, f->m, NULL, 0, 0), ROVER_E_INVALID_ARGUMENT, "n");
    EXPECT_ERROR(rover_batch_create(&b, f->m, NULL, (size_t)ROVER_MAX_BATCH + 1, 0), ROVER_E_INVALID_ARGUMENT, "n");
    EXPECT_ERROR(rover_batch_create(&b, f->m, NULL, (size_t)-1, 0), ROVER_E_INVALID_ARGUMENT, "n");
    assert_true(b == (rover_batch *)&b);
    rover_abstraction *a = (rover_abstraction *)&a;
    EXPECT_ERROR(rover_abstraction_create(&a, f->m, 0, 1, 1, 1), ROVER_E_INVALID_ARGUMENT, "time_bins");
    EXPECT_ERROR(rover_abstraction_create(&a, f->m, 1024, 1024, 5, 3), ROVER_E_LIMIT, "states");
    EXPECT_ERROR(rover_abstraction_create(&a, f->m, UINT32_MAX, UINT32_MAX, UINT32_MAX, 3), ROVER_E_INVALID_ARGUMENT,
                 "rover_abstraction_create");
    assert_true(a == (rover_abstraction *)&a);
    EXPECT_ERROR(rover_model_param_info(rover_model_param_count(), NULL, NULL, NULL, NULL, NULL),
                 ROVER_E_INVALID_ARGUMENT, "index");
}

static void non_finite_values(void **state) {
    fixture *f = *state;
    const double bad[] = {NAN, INFINITY, -INFINITY};
    for (int i = 0; i < 3; ++i) {
        EXPECT_ERROR(rover_model_set(f->m, "wait_time", bad[i]), ROVER_E_INVALID_ARGUMENT, "wait_time");
        EXPECT_ERROR(rover_learner_set(f->l, "alpha", bad[i]), ROVER_E_INVALID_ARGUMENT, "alpha");
        EXPECT_ERROR(rover_learner_set(f->l, "epsilon", bad[i]), ROVER_E_INVALID_ARGUMENT, "epsilon");
        EXPECT_ERROR(rover_learner_set(f->l, "initial_q", bad[i]), ROVER_E_INVALID_ARGUMENT, "initial_q");
        double q[120] = {0};
        q[77] = bad[i];
        EXPECT_ERROR(rover_learner_set_q(f->l, q, 120), ROVER_E_INVALID_ARGUMENT, "q[77]");
        double x[3] = {1, bad[i], 2};
        rover_summary s;
        EXPECT_ERROR(rover_summarize(x, 3, &s), ROVER_E_INVALID_ARGUMENT, "values[1]");
        rover_ttest_result r;
        EXPECT_ERROR(rover_ttest(x, 3, x, 3, 0, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "a[1]");
        const double ok[] = {1, 2, 4};
        EXPECT_ERROR(rover_ttest(ok, 3, ok, 3, 0, bad[i], &r), ROVER_E_INVALID_ARGUMENT, "confidence");
        double p;
        EXPECT_ERROR(rover_t_two_sided_p(bad[i], 3, &p), ROVER_E_INVALID_ARGUMENT, "t");
        if (i != 1) EXPECT_ERROR(rover_t_two_sided_p(1.0, bad[i], &p), ROVER_E_INVALID_ARGUMENT, "df");
        double obs[ROVER_OBS_SIZE] = {12, 10, 4, 0, 5, 0, 0};
        obs[ROVER_OBS_BATTERY] = bad[i];
        size_t n;
        EXPECT_ERROR(rover_abstraction_index(f->a, obs, ROVER_OBS_SIZE, &n), ROVER_E_INVALID_ARGUMENT, "obs[1]");
        rover_summary t;
        CHECK_OK(rover_summarize(ok, 3, &t));
        double lo, hi;
        EXPECT_ERROR(rover_mean_ci(&t, bad[i], &lo, &hi), ROVER_E_INVALID_ARGUMENT, "confidence");
        t.mean = bad[i];
        EXPECT_ERROR(rover_mean_ci(&t, 0.9, &lo, &hi), ROVER_E_INVALID_ARGUMENT, "rover_mean_ci");
    }
}

static void invalid_actions_and_choices(void **state) {
    fixture *f = *state;
    EXPECT_ERROR(rover_sim_step(f->sim, ROVER_ACTION_COUNT, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "action");
    EXPECT_ERROR(rover_sim_step(f->sim, -1, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "action");
    EXPECT_ERROR(rover_sim_step_observe(f->sim, ROVER_ACTION_COUNT, NULL, NULL, NULL, 0), ROVER_E_INVALID_ARGUMENT,
                 "action");
    EXPECT_ERROR(rover_sim_decide(f->sim, ROVER_CHOICE_COUNT, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "choice");
    EXPECT_ERROR(rover_sim_decide(f->sim, -1, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "choice");
    int32_t table[60] = {0};
    table[59] = 2;
    rover_policy *p = (rover_policy *)&p;
    EXPECT_ERROR(rover_policy_create_tabular(&p, f->a, table, 60), ROVER_E_INVALID_ARGUMENT, "choices[59]");
    EXPECT_ERROR(rover_policy_create_threshold(&p, 11), ROVER_E_INVALID_ARGUMENT, "threshold");
    EXPECT_ERROR(rover_policy_create_threshold(&p, -1), ROVER_E_INVALID_ARGUMENT, "threshold");
    assert_true(p == (rover_policy *)&p);
    CHECK_OK(rover_policy_create_callback(&p, f->a, bad_fn, NULL));
    rover_summary s;
    EXPECT_ERROR(rover_evaluate(f->m, p, 10, 1, 1, &s, NULL, 0), ROVER_E_CALLBACK, "5");
    int c;
    EXPECT_ERROR(rover_policy_choose(p, f->sim, &c), ROVER_E_CALLBACK, "rover_policy_choose");
    rover_policy_destroy(p);
    CHECK_OK(rover_batch_reset(f->b, 1, NULL, 0, NULL, 0));
    int32_t actions[3] = {0, 4, 0};
    EXPECT_ERROR(rover_batch_step(f->b, actions, 3, NULL, NULL, NULL, NULL, NULL), ROVER_E_INVALID_ARGUMENT,
                 "actions[1]");
    EXPECT_ERROR(rover_ttest_summary(NULL, NULL, 3, 0.9, NULL), ROVER_E_INVALID_ARGUMENT, "rover_ttest_summary");
    EXPECT_ERROR(rover_learner_set(f->l, "beta", 0.5), ROVER_E_INVALID_ARGUMENT, "beta");
    EXPECT_ERROR(rover_model_set(f->m, "beta", 0.5), ROVER_E_INVALID_ARGUMENT, "beta");
    EXPECT_ERROR(rover_policy_load(&p, f->m, f->path, 1u << 7), ROVER_E_INVALID_ARGUMENT, "flags");
}

static void finished_episodes(void **state) {
    fixture *f = *state;
    int done = 0;
    while (!done) CHECK_OK(rover_sim_step(f->sim, ROVER_ACTION_WAIT, NULL, &done));
    EXPECT_ERROR(rover_sim_step(f->sim, ROVER_ACTION_WAIT, NULL, NULL), ROVER_E_STATE, "rover_sim_step");
    EXPECT_ERROR(rover_sim_step_observe(f->sim, ROVER_ACTION_WAIT, NULL, NULL, NULL, 0), ROVER_E_STATE,
                 "rover_sim_step_observe");
    EXPECT_ERROR(rover_sim_investigate(f->sim, NULL, NULL, NULL), ROVER_E_STATE, "rover_sim_investigate");
    EXPECT_ERROR(rover_sim_decide(f->sim, ROVER_CHOICE_LEAVE, NULL, NULL), ROVER_E_STATE, "rover_sim_decide");
    /* Reading a finished episode is fine. */
    double obs[ROVER_OBS_SIZE];
    CHECK_OK(rover_sim_observe(f->sim, obs, ROVER_OBS_SIZE));
    int c;
    CHECK_OK(rover_policy_choose(f->th, f->sim, &c));
    size_t s;
    CHECK_OK(rover_abstraction_index_sim(f->a, f->sim, &s));
    /* A batch that was never reset. */
    rover_batch *b = NULL;
    CHECK_OK(rover_batch_create(&b, f->m, NULL, 2, ROVER_BATCH_CHOICE));
    int32_t actions[2] = {0, 1};
    EXPECT_ERROR(rover_batch_step(b, actions, 2, NULL, NULL, NULL, NULL, NULL), ROVER_E_STATE, "rover_batch_step");
    rover_batch_destroy(b);
}

static void destroy_null(void **state) {
    (void)state;
    rover_model_destroy(NULL);
    rover_sim_destroy(NULL);
    rover_abstraction_destroy(NULL);
    rover_policy_destroy(NULL);
    rover_learner_destroy(NULL);
    rover_batch_destroy(NULL);
}

/* Objects made from a model (or abstraction, or learner) outlive it, in every order. */
enum { O_MODEL, O_ABS, O_SIM, O_POLICY, O_LEARNER, O_BATCH, O_COUNT };

typedef struct objects {
    rover_model *m;
    rover_abstraction *a;
    rover_sim *sim;
    rover_policy *p;
    rover_learner *l;
    rover_batch *b;
    int alive[O_COUNT];
} objects;

static void exercise(objects *o, const rover_model *ref) {
    double obs[3 * ROVER_OBS_SIZE];
    if (o->alive[O_SIM]) {
        int done = 0;
        CHECK_OK(rover_sim_reset(o->sim, 4, 1));
        while (!done) CHECK_OK(rover_sim_decide(o->sim, ROVER_CHOICE_INVESTIGATE, NULL, &done));
    }
    if (o->alive[O_POLICY]) {
        rover_summary s;
        CHECK_OK(rover_evaluate(ref, o->p, 3, 1, 1, &s, NULL, 0));
        rover_sim *tmp = NULL;
        CHECK_OK(rover_sim_create(&tmp, ref, 2));
        int c;
        CHECK_OK(rover_policy_choose(o->p, tmp, &c));
        rover_sim_destroy(tmp);
    }
    if (o->alive[O_LEARNER]) {
        CHECK_OK(rover_learner_run(o->l, 2));
        rover_policy *g = NULL;
        CHECK_OK(rover_learner_policy(o->l, &g));
        rover_policy_destroy(g);
    }
    if (o->alive[O_BATCH]) {
        int32_t actions[3] = {1, 2, 0};
        CHECK_OK(rover_batch_reset(o->b, 3, obs, 3 * ROVER_OBS_SIZE, NULL, 0));
        CHECK_OK(rover_batch_step(o->b, actions, 3, obs, NULL, NULL, NULL, NULL));
    }
    if (o->alive[O_ABS]) {
        size_t n;
        CHECK_OK(rover_abstraction_state_count(o->a, &n));
        assert_int_equal(n, 60);
    }
    if (o->alive[O_MODEL]) {
        double v;
        CHECK_OK(rover_model_get(o->m, "day_length", &v));
    }
}

static void destroy_any_order(void **state) {
    (void)state;
    rover_model *ref = test_model();
    int perm[O_COUNT] = {0, 1, 2, 3, 4, 5};
    int count = 0;
    /* Every permutation (Heap's algorithm, iterative). */
    int c[O_COUNT] = {0};
    int i = 0;
    for (;;) {
        objects o;
        memset(&o, 0, sizeof o);
        o.m = test_model();
        CHECK_OK(rover_abstraction_create(&o.a, o.m, 6, 1, 1, 1));
        CHECK_OK(rover_sim_create(&o.sim, o.m, 1));
        int32_t table[60];
        for (int k = 0; k < 60; ++k) table[k] = k % 10 >= 5;
        CHECK_OK(rover_policy_create_tabular(&o.p, o.a, table, 60));
        CHECK_OK(rover_learner_create(&o.l, o.m, o.a, 1));
        CHECK_OK(rover_batch_create(&o.b, o.m, o.a, 3, ROVER_BATCH_PRIMITIVE));
        for (int k = 0; k < O_COUNT; ++k) o.alive[k] = 1;
        for (int k = 0; k < O_COUNT; ++k) {
            switch (perm[k]) {
                case O_MODEL: rover_model_destroy(o.m); break;
                case O_ABS: rover_abstraction_destroy(o.a); break;
                case O_SIM: rover_sim_destroy(o.sim); break;
                case O_POLICY: rover_policy_destroy(o.p); break;
                case O_LEARNER: rover_learner_destroy(o.l); break;
                case O_BATCH: rover_batch_destroy(o.b); break;
            }
            o.alive[perm[k]] = 0;
            exercise(&o, ref);
        }
        ++count;
        /* next permutation */
        while (i < O_COUNT && c[i] >= i) {
            c[i] = 0;
            ++i;
        }
        if (i >= O_COUNT) break;
        int j = i % 2 ? c[i] : 0;
        int t = perm[j];
        perm[j] = perm[i];
        perm[i] = t;
        c[i]++;
        i = 0;
    }
    assert_int_equal(count, 720);
    rover_model_destroy(ref);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(null_model_functions, setup, teardown),
        cmocka_unit_test_setup_teardown(null_sim_functions, setup, teardown),
        cmocka_unit_test_setup_teardown(null_policy_functions, setup, teardown),
        cmocka_unit_test_setup_teardown(null_evaluate_and_stats_functions, setup, teardown),
        cmocka_unit_test_setup_teardown(null_learner_and_batch_functions, setup, teardown),
        cmocka_unit_test_setup_teardown(wrong_sizes, setup, teardown),
        cmocka_unit_test_setup_teardown(bad_counts, setup, teardown),
        cmocka_unit_test_setup_teardown(non_finite_values, setup, teardown),
        cmocka_unit_test_setup_teardown(invalid_actions_and_choices, setup, teardown),
        cmocka_unit_test_setup_teardown(finished_episodes, setup, teardown),
        cmocka_unit_test(destroy_null),
        cmocka_unit_test(destroy_any_order),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
