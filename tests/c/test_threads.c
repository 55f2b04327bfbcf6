/*
 * Threads (docs/c-api.md, "Thread safety"): one model shared by several threads, each with its
 * own simulator, evaluation and learner, gives the single-threaded results;
 * the last-error message is per thread; the solver's team of threads (started
 * once per solve, given one round per time slice) gives the one-thread values,
 * also with two solves at once. Run under TSan with `ctest -L threads`.
 */
#include "test_common.h"

#include <pthread.h>

#define ROVER_MDP_EXPERIMENTAL
#include <rover-mdp/experimental.h>

#define THREADS 4
#define EPISODES 1500

static rover_model *stochastic_model(void) {
    return TEST_MODEL({"picture_time_min", 0.25}, {"picture_time_max", 0.75}, {"picture_storage_probability", 0.5},
                      {"spectrometer_time_min", 0.5}, {"spectrometer_time_max", 1.5},
                      {"spectrometer_success_easy", 0.8}, {"spectrometer_success_medium", 0.5},
                      {"spectrometer_success_hard", 0.2}, {"traverse_time_min", 0.25}, {"traverse_time_max", 1.0},
                      {"battery_initial", 6.0}, {"wait_recharge_rate", 1.0});
}

typedef struct result {
    rover_summary summary;
    rover_summary summary_mt; /* the same evaluation with 2 threads inside */
    double returns[EPISODES];
    double final_obs[ROVER_OBS_SIZE];
    double total;
    uint64_t steps;
    double q[120];
    uint64_t visits[120];
    uint64_t fingerprint;
    size_t json_len;
    int status; /* first failing status, 0 if none */
} result;

typedef struct job {
    const rover_model *model;
    const rover_abstraction *abstraction;
    const rover_policy *shared_policy;
    int index;
    result *out;
} job;

#define T_CHECK(expr)                                    \
    do {                                                 \
        int rc_ = (expr);                                \
        if (rc_ != ROVER_OK && r->status == 0) r->status = rc_; \
    } while (0)

/* The work of one thread; also run on the main thread for the reference. */
static void work(const job *j) {
    result *r = j->out;
    memset(r, 0, sizeof *r);
    rover_policy *p = NULL;
    T_CHECK(rover_policy_create_threshold(&p, 2 + j->index));
    T_CHECK(rover_evaluate(j->model, p, EPISODES, 100 + (uint64_t)j->index, 1, &r->summary, r->returns, EPISODES));
    T_CHECK(rover_evaluate(j->model, p, EPISODES, 100 + (uint64_t)j->index, 2, &r->summary_mt, NULL, 0));
    rover_policy_destroy(p);
    /* The shared tabular policy is used concurrently by every thread. */
    rover_summary s;
    T_CHECK(rover_evaluate(j->model, j->shared_policy, 300, 9, 1, &s, NULL, 0));

    rover_sim *sim = NULL;
    T_CHECK(rover_sim_create(&sim, j->model, 50 + (uint64_t)j->index));
    if (sim) {
        uint64_t rng = 7 + (uint64_t)j->index;
        int done = 0;
        while (!done && r->status == 0) {
            T_CHECK(rover_sim_step(sim, (int)(test_rand(&rng) % ROVER_ACTION_COUNT), NULL, &done));
        }
        T_CHECK(rover_sim_observe(sim, r->final_obs, ROVER_OBS_SIZE));
        T_CHECK(rover_sim_total_reward(sim, &r->total));
        T_CHECK(rover_sim_step_count(sim, &r->steps));
        rover_sim_destroy(sim);
    }

    rover_learner *l = NULL;
    T_CHECK(rover_learner_create(&l, j->model, j->abstraction, 30 + (uint64_t)j->index));
    if (l) {
        T_CHECK(rover_learner_run(l, 300));
        T_CHECK(rover_learner_q(l, r->q, 120));
        T_CHECK(rover_learner_visits(l, r->visits, 120));
        rover_learner_destroy(l);
    }
    T_CHECK(rover_model_fingerprint(j->model, &r->fingerprint));
    T_CHECK(rover_model_to_json(j->model, NULL, 0, &r->json_len));
}

static void *thread_main(void *arg) {
    work(arg);
    return NULL;
}

static void shared_model_matches_single_thread(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
    int32_t table[60];
    for (int i = 0; i < 60; ++i) table[i] = (i * 7) % 3 == 0;
    rover_policy *shared = NULL;
    CHECK_OK(rover_policy_create_tabular(&shared, a, table, 60));

    result *ref = calloc(THREADS, sizeof *ref), *got = calloc(THREADS, sizeof *got);
    job jobs[THREADS];
    for (int k = 0; k < THREADS; ++k) {
        job jr = {m, a, shared, k, &ref[k]};
        work(&jr);
        assert_int_equal(ref[k].status, 0);
        job jg = {m, a, shared, k, &got[k]};
        jobs[k] = jg;
    }
    /* Twice, to give races a second chance. */
    for (int round = 0; round < 2; ++round) {
        pthread_t th[THREADS];
        for (int k = 0; k < THREADS; ++k) assert_int_equal(pthread_create(&th[k], NULL, thread_main, &jobs[k]), 0);
        for (int k = 0; k < THREADS; ++k) assert_int_equal(pthread_join(th[k], NULL), 0);
        for (int k = 0; k < THREADS; ++k) {
            assert_int_equal(got[k].status, 0);
            assert_memory_equal(&got[k], &ref[k], sizeof got[k]);
            assert_memory_equal(&got[k].summary, &got[k].summary_mt, sizeof got[k].summary);
        }
    }
    /* The threads did different work. */
    assert_true(ref[0].summary.mean != ref[1].summary.mean);
    free(ref);
    free(got);
    rover_policy_destroy(shared);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/* Two evaluations with several threads each, at the same time. */
typedef struct eval_job {
    const rover_model *m;
    const rover_policy *p;
    rover_summary s;
    int status;
} eval_job;

static void *eval_main(void *arg) {
    eval_job *e = arg;
    e->status = rover_evaluate(e->m, e->p, 4000, 5, 3, &e->s, NULL, 0);
    return NULL;
}

static void concurrent_parallel_evaluations(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_policy *p = NULL;
    CHECK_OK(rover_policy_create_threshold(&p, 4));
    rover_summary ref;
    CHECK_OK(rover_evaluate(m, p, 4000, 5, 1, &ref, NULL, 0));
    eval_job e[2] = {{m, p, {0}, -1}, {m, p, {0}, -1}};
    pthread_t th[2];
    for (int k = 0; k < 2; ++k) assert_int_equal(pthread_create(&th[k], NULL, eval_main, &e[k]), 0);
    for (int k = 0; k < 2; ++k) assert_int_equal(pthread_join(th[k], NULL), 0);
    for (int k = 0; k < 2; ++k) {
        assert_int_equal(e[k].status, ROVER_OK);
        assert_memory_equal(&e[k].s, &ref, sizeof ref);
    }
    rover_policy_destroy(p);
    rover_model_destroy(m);
}

/* Last error: each thread sees its own message. */
typedef struct error_job {
    const rover_model *m;
    pthread_barrier_t *barrier;
    const char *name; /* an unknown parameter name, which the message will quote */
    const char *other;
    int initially_empty;
    int own_message_kept;
    int other_absent;
} error_job;

static void *error_main(void *arg) {
    error_job *e = arg;
    const char *msg = rover_last_error();
    e->initially_empty = msg != NULL && msg[0] == '\0';
    double v;
    int first = strcmp(e->name, "alpha_one") == 0;
    if (first) {
        rover_model_get(e->m, e->name, &v); /* fails: unknown name */
        pthread_barrier_wait(e->barrier);   /* the other thread now fails too */
        pthread_barrier_wait(e->barrier);
    } else {
        pthread_barrier_wait(e->barrier);
        rover_model_get(e->m, e->name, &v);
        pthread_barrier_wait(e->barrier);
    }
    msg = rover_last_error();
    e->own_message_kept = msg != NULL && strstr(msg, e->name) != NULL && strstr(msg, "rover_model_get") != NULL;
    e->other_absent = msg != NULL && strstr(msg, e->other) == NULL;
    return NULL;
}

static void last_error_is_thread_local(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    /* The main thread's own error. */
    EXPECT_ERROR(rover_policy_create_threshold(NULL, 3), ROVER_E_INVALID_ARGUMENT, "rover_policy_create_threshold");
    pthread_barrier_t barrier;
    assert_int_equal(pthread_barrier_init(&barrier, NULL, 2), 0);
    error_job e[2] = {{m, &barrier, "alpha_one", "beta_two", 0, 0, 0}, {m, &barrier, "beta_two", "alpha_one", 0, 0, 0}};
    pthread_t th[2];
    for (int k = 0; k < 2; ++k) assert_int_equal(pthread_create(&th[k], NULL, error_main, &e[k]), 0);
    for (int k = 0; k < 2; ++k) assert_int_equal(pthread_join(th[k], NULL), 0);
    pthread_barrier_destroy(&barrier);
    for (int k = 0; k < 2; ++k) {
        assert_true(e[k].initially_empty);
        assert_true(e[k].own_message_kept);
        assert_true(e[k].other_absent);
    }
    /* Untouched by the threads. */
    EXPECT_MESSAGE_HAS("rover_policy_create_threshold");
    assert_null(strstr(rover_last_error(), "alpha_one"));
    assert_null(strstr(rover_last_error(), "beta_two"));
    rover_model_destroy(m);
}

/* The solver: 1 thread, then two solves at once with 3 threads each (more
   threads than blocks of some slices, and than cores). */
typedef struct solve_job {
    const rover_model *m;
    uint32_t threads;
    double upper;
    double values[120 * 25 * 5];
    size_t cells;
    int status;
} solve_job;

static void *solve_main(void *arg) {
    solve_job *j = arg;
    rover_solver_options o;
    j->status = rover_solver_options_init(&o, ROVER_SOLVER_OPTIONS_VERSION);
    o.actions = ROVER_SOLVER_PRIMITIVE;
    o.time_step = 0.1;
    o.battery_step = 0.4;
    o.threads = j->threads;
    rover_solver *s = NULL;
    if (j->status == ROVER_OK) j->status = rover_solver_create(&s, j->m, &o);
    if (j->status == ROVER_OK) j->status = rover_solver_run(s, NULL, NULL);
    uint32_t d[4] = {0, 0, 0, 0};
    if (j->status == ROVER_OK) j->status = rover_solver_grid(s, d);
    j->cells = (size_t)d[0] * d[1] * d[2];
    if (j->status == ROVER_OK && j->cells > sizeof j->values / sizeof j->values[0]) j->status = -1;
    if (j->status == ROVER_OK) j->status = rover_solver_upper(s, &j->upper);
    if (j->status == ROVER_OK) j->status = rover_solver_value(s, j->values, j->cells);
    rover_solver_destroy(s);
    return NULL;
}

static void solver_threads_match_one(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    static solve_job ref, e[2];
    ref = (solve_job){.m = m, .threads = 1};
    solve_main(&ref);
    assert_int_equal(ref.status, ROVER_OK);
    assert_true(ref.cells == 120 * 25 * 5);
    pthread_t th[2];
    for (int k = 0; k < 2; ++k) {
        e[k] = (solve_job){.m = m, .threads = 3};
        assert_int_equal(pthread_create(&th[k], NULL, solve_main, &e[k]), 0);
    }
    for (int k = 0; k < 2; ++k) assert_int_equal(pthread_join(th[k], NULL), 0);
    for (int k = 0; k < 2; ++k) {
        assert_int_equal(e[k].status, ROVER_OK);
        assert_memory_equal(&e[k].upper, &ref.upper, sizeof ref.upper);
        assert_true(e[k].cells == ref.cells);
        assert_memory_equal(e[k].values, ref.values, ref.cells * sizeof(double));
    }
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shared_model_matches_single_thread),
        cmocka_unit_test(concurrent_parallel_evaluations),
        cmocka_unit_test(last_error_is_thread_local),
        cmocka_unit_test(solver_threads_match_one),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
