/* Batches of simulators: equality with individual simulators, next-step autoreset. */
#include "test_common.h"

#define N 5

/* Short stochastic days, so that many episodes end during a test. */
static rover_model *short_day_model(void) {
    return TEST_MODEL({"day_length", 3.0}, {"picture_time_min", 0.25}, {"picture_time_max", 0.75},
                      {"picture_storage_probability", 0.5}, {"spectrometer_time_min", 0.5},
                      {"spectrometer_time_max", 1.5}, {"spectrometer_success_easy", 0.8},
                      {"spectrometer_success_medium", 0.5}, {"spectrometer_success_hard", 0.2},
                      {"traverse_time_min", 0.25}, {"traverse_time_max", 1.0}, {"battery_initial", 3.0});
}

typedef struct mirror {
    rover_sim *sims[N];
    int pending[N];
} mirror;

static void mirror_reset(mirror *mr, const rover_model *m, uint64_t seed) {
    for (int i = 0; i < N; ++i) {
        if (!mr->sims[i]) CHECK_OK(rover_sim_create(&mr->sims[i], m, 0));
        CHECK_OK(rover_sim_reset(mr->sims[i], seed + (uint64_t)i, 0));
        mr->pending[i] = 0;
    }
}

static void mirror_free(mirror *mr) {
    for (int i = 0; i < N; ++i) rover_sim_destroy(mr->sims[i]);
}

static void check_obs(const mirror *mr, const double *obs, const int64_t *abs, const rover_abstraction *a) {
    for (int i = 0; i < N; ++i) {
        double o[ROVER_OBS_SIZE];
        CHECK_OK(rover_sim_observe(mr->sims[i], o, ROVER_OBS_SIZE));
        assert_memory_equal(o, obs + i * ROVER_OBS_SIZE, sizeof o);
        if (abs) {
            size_t s = 0;
            CHECK_OK(rover_abstraction_index_sim(a, mr->sims[i], &s));
            assert_int_equal(abs[i], (int64_t)s);
        }
    }
}

/* Steps the mirror as the batch documents; returns the number of terminations. */
static int mirror_step(mirror *mr, const int32_t *actions, int mode, const double *rewards, const uint8_t *term,
                       const double *returns) {
    int terminated = 0;
    for (int i = 0; i < N; ++i) {
        double r = 0.0;
        int done = 0;
        if (mr->pending[i]) {
            CHECK_OK(rover_sim_reset_next(mr->sims[i]));
            mr->pending[i] = 0;
        } else if (mode == ROVER_BATCH_PRIMITIVE) {
            CHECK_OK(rover_sim_step(mr->sims[i], actions[i], &r, &done));
        } else {
            CHECK_OK(rover_sim_decide(mr->sims[i], actions[i], &r, &done));
        }
        mr->pending[i] = done;
        terminated += done;
        CHECK_DBL_EQ(rewards[i], r);
        assert_int_equal(term[i], done);
        double total;
        CHECK_OK(rover_sim_total_reward(mr->sims[i], &total));
        CHECK_DBL_EQ(returns[i], total);
    }
    return terminated;
}

static void run_against_mirror(int mode, int with_abstraction) {
    rover_model *m = short_day_model();
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 2, 1, 3));
    rover_batch *b = (rover_batch *)&b;
    CHECK_OK(rover_batch_create(&b, m, with_abstraction ? a : NULL, N, mode));
    assert_true(b != (rover_batch *)&b);
    size_t n = 0;
    CHECK_OK(rover_batch_size(b, &n));
    assert_int_equal(n, N);
    rover_model_destroy(m); /* the batch keeps its own copy */
    m = short_day_model();

    mirror mr;
    memset(&mr, 0, sizeof mr);
    double obs[N * ROVER_OBS_SIZE], rewards[N], returns[N];
    int64_t abs[N];
    uint8_t term[N];
    int64_t *absp = with_abstraction ? abs : NULL;
    const uint64_t seed = 1000;
    CHECK_OK(rover_batch_reset(b, seed, obs, N * ROVER_OBS_SIZE, absp, N));
    mirror_reset(&mr, m, seed);
    check_obs(&mr, obs, absp, a);

    uint64_t rng = 8;
    const int limit = mode == ROVER_BATCH_PRIMITIVE ? ROVER_ACTION_COUNT : ROVER_CHOICE_COUNT;
    int terminations = 0, resets_seen = 0;
    for (int step = 0; step < 1500; ++step) {
        int32_t actions[N];
        for (int i = 0; i < N; ++i) actions[i] = (int32_t)(test_rand(&rng) % (uint64_t)limit);
        int pending_before = 0;
        for (int i = 0; i < N; ++i) pending_before += mr.pending[i];
        if (step % 7 == 3) {
            /* An invalid action anywhere changes nothing, pending resets included. */
            int32_t bad[N];
            memcpy(bad, actions, sizeof bad);
            bad[step % N] = step % 2 ? limit : -1;
            for (int i = 0; i < N; ++i) rewards[i] = -123.0;
            char what[32];
            snprintf(what, sizeof what, "actions[%d]", step % N);
            EXPECT_ERROR(rover_batch_step(b, bad, N, obs, absp, rewards, term, returns), ROVER_E_INVALID_ARGUMENT, what);
            for (int i = 0; i < N; ++i) CHECK_DBL_EQ(rewards[i], -123.0);
        }
        CHECK_OK(rover_batch_step(b, actions, N, obs, absp, rewards, term, returns));
        terminations += mirror_step(&mr, actions, mode, rewards, term, returns);
        resets_seen += pending_before;
        check_obs(&mr, obs, absp, a);
        /* Outputs may be left out. */
        if (step % 11 == 5) {
            for (int i = 0; i < N; ++i) actions[i] = (int32_t)(test_rand(&rng) % (uint64_t)limit);
            CHECK_OK(rover_batch_step(b, actions, N, NULL, NULL, rewards, term, returns));
            terminations += mirror_step(&mr, actions, mode, rewards, term, returns);
            CHECK_OK(rover_batch_step(b, actions, N, NULL, NULL, NULL, NULL, NULL));
            for (int i = 0; i < N; ++i) {
                double r = 0;
                int done = 0;
                if (mr.pending[i]) {
                    CHECK_OK(rover_sim_reset_next(mr.sims[i]));
                } else if (mode == ROVER_BATCH_PRIMITIVE) {
                    CHECK_OK(rover_sim_step(mr.sims[i], actions[i], &r, &done));
                } else {
                    CHECK_OK(rover_sim_decide(mr.sims[i], actions[i], &r, &done));
                }
                mr.pending[i] = done;
            }
        }
    }
    assert_true(terminations > 30);
    assert_true(resets_seen > 30);

    /* A reset in the middle of episodes starts every environment afresh, and cancels
       pending autoresets. */
    CHECK_OK(rover_batch_reset(b, 77, obs, N * ROVER_OBS_SIZE, absp, N));
    mirror_reset(&mr, m, 77);
    check_obs(&mr, obs, absp, a);
    for (int step = 0; step < 200; ++step) {
        int32_t actions[N];
        for (int i = 0; i < N; ++i) actions[i] = (int32_t)(test_rand(&rng) % (uint64_t)limit);
        CHECK_OK(rover_batch_step(b, actions, N, obs, absp, rewards, term, returns));
        mirror_step(&mr, actions, mode, rewards, term, returns);
        check_obs(&mr, obs, absp, a);
        if (step == 100) {
            CHECK_OK(rover_batch_reset(b, 5, NULL, 0, NULL, 0));
            mirror_reset(&mr, m, 5);
        }
    }
    mirror_free(&mr);
    rover_batch_destroy(b);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void primitive_mode(void **state) {
    (void)state;
    run_against_mirror(ROVER_BATCH_PRIMITIVE, 1);
    run_against_mirror(ROVER_BATCH_PRIMITIVE, 0);
}

static void choice_mode(void **state) {
    (void)state;
    run_against_mirror(ROVER_BATCH_CHOICE, 1);
    run_against_mirror(ROVER_BATCH_CHOICE, 0);
}

/* The step after a termination: action ignored, reward 0, start state of the next episode. */
static void autoreset_by_hand(void **state) {
    (void)state;
    /* One decision a day: leaving drives 20 h on a 10 h day. */
    rover_model *m = TEST_MODEL({"day_length", 10.0}, {"traverse_time_min", 20.0}, {"traverse_time_max", 20.0},
                                {"traverse_energy_rate", 0.0});
    rover_batch *b = NULL;
    CHECK_OK(rover_batch_create(&b, m, NULL, 1, ROVER_BATCH_CHOICE));
    double obs[ROVER_OBS_SIZE], r = -1, ret = -1;
    uint8_t t = 9;
    CHECK_OK(rover_batch_reset(b, 3, obs, ROVER_OBS_SIZE, NULL, 0));
    CHECK_DBL_EQ(obs[ROVER_OBS_TIME], 10.0);
    int32_t inv = ROVER_CHOICE_INVESTIGATE;
    CHECK_OK(rover_batch_step(b, &inv, 1, obs, NULL, &r, &t, &ret));
    assert_int_equal(t, 1);
    CHECK_DBL_EQ(r, 5.0 * 16.0); /* importance 5 * f21 */
    CHECK_DBL_EQ(ret, 80.0);
    CHECK_DBL_EQ(obs[ROVER_OBS_TIME], 0.0); /* the terminal state: the day is over */
    CHECK_OK(rover_batch_step(b, &inv, 1, obs, NULL, &r, &t, &ret));
    assert_int_equal(t, 0);
    CHECK_DBL_EQ(r, 0.0);
    CHECK_DBL_EQ(ret, 0.0);
    CHECK_DBL_EQ(obs[ROVER_OBS_TIME], 10.0);
    CHECK_DBL_EQ(obs[ROVER_OBS_PICTURES], 0.0);
    CHECK_DBL_EQ(obs[ROVER_OBS_IMPORTANCE], 5.0);
    int32_t leave = ROVER_CHOICE_LEAVE;
    CHECK_OK(rover_batch_step(b, &leave, 1, obs, NULL, &r, &t, &ret));
    assert_int_equal(t, 1);
    CHECK_DBL_EQ(r, 5.0 * 0.5);
    rover_batch_destroy(b);
    rover_model_destroy(m);
}

static void errors(void **state) {
    (void)state;
    rover_model *m = short_day_model();
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
    rover_batch *b = (rover_batch *)&b;
    EXPECT_ERROR(rover_batch_create(&b, m, NULL, 0, ROVER_BATCH_PRIMITIVE), ROVER_E_INVALID_ARGUMENT, "n");
    EXPECT_ERROR(rover_batch_create(&b, m, NULL, (size_t)ROVER_MAX_BATCH + 1, ROVER_BATCH_PRIMITIVE),
                 ROVER_E_INVALID_ARGUMENT, "n");
    EXPECT_ERROR(rover_batch_create(&b, m, NULL, SIZE_MAX, ROVER_BATCH_PRIMITIVE), ROVER_E_INVALID_ARGUMENT, "n");
    EXPECT_ERROR(rover_batch_create(&b, m, NULL, 4, 2), ROVER_E_INVALID_ARGUMENT, "mode");
    EXPECT_ERROR(rover_batch_create(&b, m, NULL, 4, -1), ROVER_E_INVALID_ARGUMENT, "mode");
    EXPECT_ERROR(rover_batch_create(&b, NULL, NULL, 4, 0), ROVER_E_INVALID_ARGUMENT, "model");
    EXPECT_ERROR(rover_batch_create(NULL, m, NULL, 4, 0), ROVER_E_INVALID_ARGUMENT, "out");
    rover_model *other = TEST_MODEL({"day_length", 4.0});
    EXPECT_ERROR(rover_batch_create(&b, other, a, 4, 0), ROVER_E_MISMATCH, "rover_batch_create");
    rover_model_destroy(other);
    assert_true(b == (rover_batch *)&b);

    CHECK_OK(rover_batch_create(&b, m, NULL, 4, ROVER_BATCH_PRIMITIVE));
    int32_t actions[4] = {0, 1, 2, 3};
    double obs[4 * ROVER_OBS_SIZE], rewards[4];
    int64_t abs[4];
    /* Never reset. */
    EXPECT_ERROR(rover_batch_step(b, actions, 4, obs, NULL, rewards, NULL, NULL), ROVER_E_STATE, "reset");
    /* Short arrays, and abstract states without an abstraction. */
    EXPECT_ERROR(rover_batch_reset(b, 1, obs, 4 * ROVER_OBS_SIZE - 1, NULL, 0), ROVER_E_INVALID_ARGUMENT, "obs");
    EXPECT_ERROR(rover_batch_reset(b, 1, NULL, 0, abs, 4), ROVER_E_INVALID_ARGUMENT, "abstraction");
    EXPECT_ERROR(rover_batch_reset(NULL, 1, NULL, 0, NULL, 0), ROVER_E_INVALID_ARGUMENT, "batch");
    CHECK_OK(rover_batch_reset(b, 1, obs, 4 * ROVER_OBS_SIZE, NULL, 0));
    EXPECT_ERROR(rover_batch_step(b, actions, 3, obs, NULL, rewards, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "n");
    EXPECT_ERROR(rover_batch_step(b, actions, 5, obs, NULL, rewards, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "n");
    EXPECT_ERROR(rover_batch_step(b, NULL, 4, obs, NULL, rewards, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "actions");
    EXPECT_ERROR(rover_batch_step(b, actions, 4, obs, abs, rewards, NULL, NULL), ROVER_E_INVALID_ARGUMENT,
                 "abstraction");
    EXPECT_ERROR(rover_batch_step(NULL, actions, 4, obs, NULL, rewards, NULL, NULL), ROVER_E_INVALID_ARGUMENT,
                 "batch");
    size_t n = 99;
    EXPECT_ERROR(rover_batch_size(NULL, &n), ROVER_E_INVALID_ARGUMENT, "batch");
    EXPECT_ERROR(rover_batch_size(b, NULL), ROVER_E_INVALID_ARGUMENT, "out");
    assert_int_equal(n, 99);
    rover_batch_destroy(b);

    /* With an abstraction: short abstract-state array. */
    CHECK_OK(rover_batch_create(&b, m, a, 4, ROVER_BATCH_CHOICE));
    EXPECT_ERROR(rover_batch_reset(b, 1, NULL, 0, abs, 3), ROVER_E_INVALID_ARGUMENT, "abstract_states");
    CHECK_OK(rover_batch_reset(b, 1, NULL, 0, abs, 4));
    int32_t choices[4] = {0, 1, 1, 0};
    CHECK_OK(rover_batch_step(b, choices, 4, obs, abs, rewards, NULL, NULL));
    choices[2] = 2; /* a primitive action that is not a choice */
    EXPECT_ERROR(rover_batch_step(b, choices, 4, obs, abs, rewards, NULL, NULL), ROVER_E_INVALID_ARGUMENT,
                 "actions[2]");
    rover_batch_destroy(b);
    rover_batch_destroy(NULL);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(primitive_mode),
        cmocka_unit_test(choice_mode),
        cmocka_unit_test(autoreset_by_hand),
        cmocka_unit_test(errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
