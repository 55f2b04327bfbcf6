/*
 * The simulator, rule by rule, on the explicit test model (test_common.h):
 * day 12 h (solar window: time remaining in [4, 8]), battery 10 Ah, storage 4,
 * picture 0.5 h / 1 Ah / always fills storage, spectrometer 1 h / 2 Ah /
 * always succeeds, wait 0.25 h at +0.5 Ah/h, traverse 1 h at 1 Ah/h,
 * f00 .5, f10 1, f20 2, f01 4, f11 8, f21 16, start site easy, importance 5.
 */
#include "test_common.h"

static const double F[3][2] = {{0.5, 4.0}, {1.0, 8.0}, {2.0, 16.0}}; /* f(pictures, spectrometer) of TEST_BASE */

static rover_sim *new_sim(const rover_model *m, uint64_t seed) {
    rover_sim *sim = (rover_sim *)&sim;
    CHECK_OK(rover_sim_create(&sim, m, seed));
    assert_true(sim != (rover_sim *)&sim);
    return sim;
}

static uint64_t step_count(const rover_sim *sim) {
    uint64_t n = 12345;
    CHECK_OK(rover_sim_step_count(sim, &n));
    return n;
}

static double total_reward(const rover_sim *sim) {
    double t = NAN;
    CHECK_OK(rover_sim_total_reward(sim, &t));
    return t;
}

static void start_state(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_sim *sim = new_sim(m, 1);
    CHECK_OBS(sim, 12.0, 10.0, 4.0, ROVER_DIFFICULTY_EASY, 5.0, 0.0, 0.0);
    assert_int_equal(test_is_done(sim), 0);
    CHECK_DBL_EQ(total_reward(sim), 0.0);
    assert_int_equal(step_count(sim), 0);
    /* After some steps a reset returns to s0, whatever the seed and episode. */
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    test_step(sim, ROVER_ACTION_LEAVE, 0);
    CHECK_OK(rover_sim_reset(sim, 99, 123456789));
    CHECK_OBS(sim, 12.0, 10.0, 4.0, ROVER_DIFFICULTY_EASY, 5.0, 0.0, 0.0);
    CHECK_DBL_EQ(total_reward(sim), 0.0);
    assert_int_equal(step_count(sim), 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    m = TEST_MODEL({"start_importance", 7}, {"start_difficulty", 2}, {"battery_initial", 3}, {"storage_capacity", 2},
                   {"day_length", 9});
    sim = new_sim(m, 5);
    CHECK_OBS(sim, 9.0, 3.0, 2.0, ROVER_DIFFICULTY_HARD, 7.0, 0.0, 0.0);
    CHECK_OK(rover_sim_reset_next(sim));
    CHECK_OBS(sim, 9.0, 3.0, 2.0, ROVER_DIFFICULTY_HARD, 7.0, 0.0, 0.0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

static void picture(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_sim *sim = new_sim(m, 1);
    /* Morning (outside the window): time -0.5, battery -1, storage -1 (probability 1). */
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_PICTURE, 0), 0.0);
    CHECK_OBS(sim, 11.5, 9.0, 3.0, 0, 5, 1, 0);
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_PICTURE, 0), 0.0);
    CHECK_OBS(sim, 11.0, 8.0, 2.0, 0, 5, 2, 0);
    /* A third picture still costs time, energy and storage, but pictures stay at 2. */
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_PICTURE, 0), 0.0);
    CHECK_OBS(sim, 10.5, 7.0, 1.0, 0, 5, 2, 0);
    assert_int_equal(step_count(sim), 3);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* Storage probability 0: pictures never use storage. */
    m = TEST_MODEL({"picture_storage_probability", 0.0});
    sim = new_sim(m, 1);
    for (int i = 0; i < 3; ++i) test_step(sim, ROVER_ACTION_PICTURE, 0);
    CHECK_OBS(sim, 10.5, 7.0, 4.0, 0, 5, 2, 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* A battery holding exactly the picture's energy is enough. */
    m = TEST_MODEL({"battery_initial", 1.0});
    sim = new_sim(m, 1);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    CHECK_OBS(sim, 11.5, 0.0, 3.0, 0, 5, 1, 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* A probability p of filling storage is a probability p (not 1 - p). */
static void picture_storage_probability_is_used(void **state) {
    (void)state;
    const double p = 0.25;
    const int n = 4000;
    rover_model *m = TEST_MODEL({"picture_storage_probability", p});
    rover_sim *sim = new_sim(m, 2024);
    int fills = 0;
    for (int e = 0; e < n; ++e) {
        CHECK_OK(rover_sim_reset(sim, 2024, (uint64_t)e));
        test_step(sim, ROVER_ACTION_PICTURE, 0);
        fills += test_obs_get(sim, ROVER_OBS_STORAGE) == 3.0;
    }
    double sd = sqrt(n * p * (1 - p));
    CHECK_NEAR(fills, n * p, 5 * sd);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

static void spectrometer(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_sim *sim = new_sim(m, 1);
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_SPECTROMETER, 0), 0.0);
    CHECK_OBS(sim, 11.0, 8.0, 4.0, 0, 5, 0, 1);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    static const char *names[3] = {"spectrometer_success_easy", "spectrometer_success_medium",
                                   "spectrometer_success_hard"};
    for (int d = 0; d < 3; ++d) {
        /* Success probability 1 at this difficulty and 0 at the others: success. */
        rover_model *ok = TEST_MODEL({"start_difficulty", d}, {names[0], d == 0}, {names[1], d == 1}, {names[2], d == 2});
        /* And the reverse: failure, but the time and energy are spent. */
        rover_model *ko = TEST_MODEL({"start_difficulty", d}, {names[0], d != 0}, {names[1], d != 1}, {names[2], d != 2});
        for (uint64_t e = 0; e < 20; ++e) {
            rover_sim *s1 = new_sim(ok, e), *s2 = new_sim(ko, e);
            test_step(s1, ROVER_ACTION_SPECTROMETER, 0);
            test_step(s2, ROVER_ACTION_SPECTROMETER, 0);
            CHECK_OBS(s1, 11.0, 8.0, 4.0, d, 5, 0, 1);
            CHECK_OBS(s2, 11.0, 8.0, 4.0, d, 5, 0, 0);
            /* Once satisfactory, the data stay satisfactory. */
            test_step(s1, ROVER_ACTION_SPECTROMETER, 0);
            CHECK_DBL_EQ(test_obs_get(s1, ROVER_OBS_SPECTROMETER), 1.0);
            rover_sim_destroy(s1);
            rover_sim_destroy(s2);
        }
        rover_model_destroy(ok);
        rover_model_destroy(ko);
    }
}

static void spectrometer_probability_is_used(void **state) {
    (void)state;
    const double p = 0.25;
    const int n = 4000;
    rover_model *m = TEST_MODEL({"spectrometer_success_medium", p}, {"start_difficulty", 1});
    rover_sim *sim = new_sim(m, 77);
    int ok = 0;
    for (int e = 0; e < n; ++e) {
        CHECK_OK(rover_sim_reset(sim, 77, (uint64_t)e));
        test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
        ok += test_obs_get(sim, ROVER_OBS_SPECTROMETER) == 1.0;
    }
    CHECK_NEAR(ok, n * p, 5 * sqrt(n * p * (1 - p)));
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

static void wait_recharges_outside_window(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"battery_initial", 5.0});
    rover_sim *sim = new_sim(m, 1);
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_WAIT, 0), 0.0);
    CHECK_OBS(sim, 11.75, 5.125, 4, 0, 5, 0, 0); /* +0.5 Ah/h * 0.25 h */
    test_step(sim, ROVER_ACTION_WAIT, 0);
    CHECK_OBS(sim, 11.5, 5.25, 4, 0, 5, 0, 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* The charge never exceeds the capacity. */
    m = TEST_MODEL({"battery_initial", 9.9375});
    sim = new_sim(m, 1);
    test_step(sim, ROVER_ACTION_WAIT, 0);
    CHECK_OBS(sim, 11.75, 10.0, 4, 0, 5, 0, 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* Afternoon: 8 spectrometer runs bring the rover from 12 h to 4 h. */
    m = test_model();
    sim = new_sim(m, 1);
    test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
    test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
    test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
    CHECK_OBS(sim, 9.0, 4.0, 4, 0, 5, 0, 1);
    test_step(sim, ROVER_ACTION_SPECTROMETER, 0); /* 9 -> 8: reaches the window, battery full */
    CHECK_OBS(sim, 8.0, 10.0, 4, 0, 5, 0, 1);
    for (int i = 0; i < 4; ++i) test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
    CHECK_OBS(sim, 4.0, 10.0, 4, 0, 5, 0, 1);
    /* 4 -> 3.5: starts at the window's edge, then spends 1 Ah after it. */
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    CHECK_OBS(sim, 3.5, 9.0, 3, 0, 5, 1, 1);
    /* Outside the window again: waiting recharges at the rate. */
    test_step(sim, ROVER_ACTION_WAIT, 0);
    CHECK_OBS(sim, 3.25, 9.125, 3, 0, 5, 1, 1);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* Rate 0: waiting only passes time. */
    m = TEST_MODEL({"battery_initial", 5.0}, {"wait_recharge_rate", 0.0});
    sim = new_sim(m, 1);
    test_step(sim, ROVER_ACTION_WAIT, 0);
    CHECK_OBS(sim, 11.75, 5.0, 4, 0, 5, 0, 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

static void battery_full_inside_window(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"battery_initial", 2.0});
    rover_sim *sim = new_sim(m, 1);
    for (int i = 0; i < 15; ++i) test_step(sim, ROVER_ACTION_WAIT, 0);
    CHECK_OBS(sim, 8.25, 3.875, 4, 0, 5, 0, 0); /* still before the window: 2 + 15 * 0.125 */
    test_step(sim, ROVER_ACTION_WAIT, 0);      /* 8.25 -> 8 = 2 * 12 / 3: inside */
    CHECK_OBS(sim, 8.0, 10.0, 4, 0, 5, 0, 0);
    /* Inside the window the battery stays full whatever an action uses. */
    test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
    CHECK_OBS(sim, 7.0, 10.0, 4, 0, 5, 0, 1);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    CHECK_OBS(sim, 6.5, 10.0, 3, 0, 5, 1, 1);
    test_step(sim, ROVER_ACTION_LEAVE, 0);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_TIME), 5.5);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_BATTERY), 10.0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* The window scales with the day: day 6 h, window [2, 4]. */
    m = TEST_MODEL({"day_length", 6.0}, {"battery_initial", 0.0});
    sim = new_sim(m, 1);
    for (int i = 0; i < 7; ++i) test_step(sim, ROVER_ACTION_WAIT, 0);
    CHECK_OBS(sim, 4.25, 0.875, 4, 0, 5, 0, 0);
    test_step(sim, ROVER_ACTION_WAIT, 0);
    CHECK_OBS(sim, 4.0, 10.0, 4, 0, 5, 0, 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

static void leave_rewards_and_moves(void **state) {
    (void)state;
    rover_model *m = test_model();
    /* reward = importance * f(pictures, spectrometer), for each combination. */
    for (int p = 0; p <= 3; ++p) {
        for (int s = 0; s <= 1; ++s) {
            rover_sim *sim = new_sim(m, (uint64_t)(10 * p + s));
            for (int i = 0; i < p; ++i) test_step(sim, ROVER_ACTION_PICTURE, 0);
            if (s) test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
            double before_time = test_obs_get(sim, ROVER_OBS_TIME);
            double before_battery = test_obs_get(sim, ROVER_OBS_BATTERY);
            double r = test_step(sim, ROVER_ACTION_LEAVE, 0);
            CHECK_DBL_EQ(r, 5.0 * F[p > 2 ? 2 : p][s]);
            test_obs o = test_observe(sim);
            CHECK_DBL_EQ(o.v[ROVER_OBS_TIME], before_time - 1.0);
            CHECK_DBL_EQ(o.v[ROVER_OBS_BATTERY], before_battery - 1.0);
            CHECK_DBL_EQ(o.v[ROVER_OBS_PICTURES], 0.0);
            CHECK_DBL_EQ(o.v[ROVER_OBS_SPECTROMETER], 0.0);
            CHECK_DBL_EQ(o.v[ROVER_OBS_STORAGE], 4.0 - p);
            CHECK_DBL_EQ(total_reward(sim), r);
            /* At the new site, its own importance counts. */
            test_step(sim, ROVER_ACTION_PICTURE, 0);
            double imp = test_obs_get(sim, ROVER_OBS_IMPORTANCE);
            CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_LEAVE, 0), imp * F[1][0]);
            CHECK_DBL_EQ(total_reward(sim), r + imp * F[1][0]);
            rover_sim_destroy(sim);
        }
    }
    rover_model_destroy(m);
    /* Importance 0 and 9 at the start. */
    for (int imp = 0; imp <= 9; imp += 9) {
        m = TEST_MODEL({"start_importance", imp});
        rover_sim *sim = new_sim(m, 1);
        test_step(sim, ROVER_ACTION_PICTURE, 0);
        test_step(sim, ROVER_ACTION_PICTURE, 0);
        test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
        CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_LEAVE, 0), imp * F[2][1]);
        rover_sim_destroy(sim);
        rover_model_destroy(m);
    }
}

/* The next site's importance (0..9) and difficulty (0..2) are uniform. */
static void new_site_is_uniform(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_sim *sim = new_sim(m, 3);
    const int n = 10000;
    int imp[10] = {0}, dif[3] = {0};
    for (int e = 0; e < n; ++e) {
        CHECK_OK(rover_sim_reset(sim, 3, (uint64_t)e));
        test_step(sim, ROVER_ACTION_LEAVE, 0);
        test_obs o = test_observe(sim);
        double i = o.v[ROVER_OBS_IMPORTANCE], d = o.v[ROVER_OBS_DIFFICULTY];
        assert_true(i == floor(i) && i >= 0 && i <= 9);
        assert_true(d == floor(d) && d >= 0 && d <= 2);
        imp[(int)i]++;
        dif[(int)d]++;
    }
    for (int i = 0; i < 10; ++i) CHECK_NEAR(imp[i], n / 10.0, 5 * sqrt(n * 0.1 * 0.9));
    for (int d = 0; d < 3; ++d) CHECK_NEAR(dif[d], n / 3.0, 5 * sqrt(n * (1.0 / 3) * (2.0 / 3)));
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* Durations are uniform on [min, max]; the traverse uses rate * duration. */
static void durations_are_uniform(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"traverse_time_min", 0.5}, {"traverse_time_max", 1.5}, {"traverse_energy_rate", 2.0},
                                {"picture_time_min", 0.25}, {"picture_time_max", 0.75});
    rover_sim *sim = new_sim(m, 11);
    const int n = 4000;
    double sum_t = 0, min_t = 1e9, max_t = -1e9, sum_p = 0;
    for (int e = 0; e < n; ++e) {
        CHECK_OK(rover_sim_reset(sim, 11, (uint64_t)e));
        test_step(sim, ROVER_ACTION_LEAVE, 0);
        test_obs o = test_observe(sim);
        double dt = 12.0 - o.v[ROVER_OBS_TIME];
        assert_true(dt >= 0.5 && dt <= 1.5);
        CHECK_REL(10.0 - o.v[ROVER_OBS_BATTERY], 2.0 * dt, 1e-12);
        sum_t += dt;
        if (dt < min_t) min_t = dt;
        if (dt > max_t) max_t = dt;
        double t0 = o.v[ROVER_OBS_TIME];
        test_step(sim, ROVER_ACTION_PICTURE, 0);
        double dp = t0 - test_obs_get(sim, ROVER_OBS_TIME);
        assert_true(dp >= 0.25 && dp <= 0.75);
        sum_p += dp;
    }
    /* Uniform on an interval of width w: sd w / sqrt(12). */
    CHECK_NEAR(sum_t / n, 1.0, 5 * (1.0 / sqrt(12.0)) / sqrt(n));
    CHECK_NEAR(sum_p / n, 0.5, 5 * (0.5 / sqrt(12.0)) / sqrt(n));
    assert_true(min_t < 0.51 && max_t > 1.49);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* An action the resources do not allow is carried out as a wait. */
static void infeasible_actions_wait(void **state) {
    (void)state;
    /* No storage: a picture waits. */
    rover_model *m = TEST_MODEL({"storage_capacity", 0}, {"battery_initial", 5.0});
    rover_sim *sim = new_sim(m, 1);
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_PICTURE, 0), 0.0);
    CHECK_OBS(sim, 11.75, 5.125, 0, 0, 5, 0, 0);
    assert_int_equal(step_count(sim), 1);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* Too little battery for a picture (1 Ah). */
    m = TEST_MODEL({"battery_initial", 0.5});
    sim = new_sim(m, 1);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    CHECK_OBS(sim, 11.75, 0.625, 4, 0, 5, 0, 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* Too little for the spectrometer (2 Ah). */
    m = TEST_MODEL({"battery_initial", 1.5});
    sim = new_sim(m, 1);
    test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
    CHECK_OBS(sim, 11.75, 1.625, 4, 0, 5, 0, 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* Too little to drive (1 Ah/h * 1 h): no reward, no new site. */
    m = TEST_MODEL({"battery_initial", 0.5});
    sim = new_sim(m, 1);
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_LEAVE, 0), 0.0);
    CHECK_OBS(sim, 11.75, 0.625, 4, 0, 5, 0, 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* The drive needs its largest cost, rate * traverse_time_max = 1.5 Ah. */
    m = TEST_MODEL({"battery_initial", 1.25}, {"traverse_time_min", 0.5}, {"traverse_time_max", 1.5});
    sim = new_sim(m, 1);
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_LEAVE, 0), 0.0);
    CHECK_OBS(sim, 11.75, 1.375, 4, 0, 5, 0, 0);
    test_step(sim, ROVER_ACTION_WAIT, 0); /* 1.5 Ah now */
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_LEAVE, 0), 5.0 * F[0][0]);
    assert_true(test_obs_get(sim, ROVER_OBS_TIME) < 11.5);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* An action that cannot start draws no random number: a picture without storage
   (done as a wait) leaves the stream where a wait leaves it. */
static void infeasible_action_draws_nothing(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"storage_capacity", 0}, {"battery_initial", 5.0}, {"traverse_time_min", 0.5},
                                {"traverse_time_max", 1.5}, {"spectrometer_success_easy", 0.5});
    rover_sim *a = new_sim(m, 1), *b = new_sim(m, 1);
    for (uint64_t e = 0; e < 50; ++e) {
        CHECK_OK(rover_sim_reset(a, 6, e));
        CHECK_OK(rover_sim_reset(b, 6, e));
        test_step(a, ROVER_ACTION_PICTURE, 0); /* no storage: a wait */
        test_step(b, ROVER_ACTION_WAIT, 0);
        test_step(a, ROVER_ACTION_LEAVE, 0);
        test_step(b, ROVER_ACTION_LEAVE, 0);
        test_step(a, ROVER_ACTION_SPECTROMETER, -1);
        test_step(b, ROVER_ACTION_SPECTROMETER, -1);
        test_obs oa = test_observe(a), ob = test_observe(b);
        assert_memory_equal(&oa, &ob, sizeof oa);
    }
    rover_sim_destroy(a);
    rover_sim_destroy(b);
    rover_model_destroy(m);
}

/* An action longer than the time left ends the day without its effect. */
static void overlong_action_ends_day(void **state) {
    (void)state;
    /* A 2 h spectrometer run with 1.5 h left: no data; the site is credited as it was. */
    rover_model *m = TEST_MODEL({"day_length", 2.0}, {"spectrometer_time_min", 2.0}, {"spectrometer_time_max", 2.0});
    rover_sim *sim = new_sim(m, 1);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    double r = NAN;
    int done = -1;
    CHECK_OK(rover_sim_step(sim, ROVER_ACTION_SPECTROMETER, &r, &done));
    assert_int_equal(done, 1);
    CHECK_DBL_EQ(r, 5.0 * F[1][0]);
    test_obs o = test_observe(sim);
    CHECK_DBL_EQ(o.v[ROVER_OBS_TIME], 0.0);
    CHECK_DBL_EQ(o.v[ROVER_OBS_PICTURES], 1.0);
    CHECK_DBL_EQ(o.v[ROVER_OBS_SPECTROMETER], 0.0);
    CHECK_DBL_EQ(o.v[ROVER_OBS_STORAGE], 3.0);
    CHECK_DBL_EQ(total_reward(sim), 5.0 * F[1][0]);
    assert_int_equal(test_is_done(sim), 1);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* A 3 h picture with 2 h left: no picture, no storage used. */
    m = TEST_MODEL({"day_length", 2.0}, {"picture_time_min", 3.0}, {"picture_time_max", 3.0});
    sim = new_sim(m, 1);
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_PICTURE, 1), 5.0 * F[0][0]);
    o = test_observe(sim);
    CHECK_DBL_EQ(o.v[ROVER_OBS_PICTURES], 0.0);
    CHECK_DBL_EQ(o.v[ROVER_OBS_STORAGE], 4.0);
    CHECK_DBL_EQ(o.v[ROVER_OBS_TIME], 0.0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* A drive past the end: the site left is credited once, no new site. */
    m = TEST_MODEL({"day_length", 2.0}, {"traverse_time_min", 3.0}, {"traverse_time_max", 3.0});
    sim = new_sim(m, 1);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_LEAVE, 1), 5.0 * F[2][0]);
    CHECK_DBL_EQ(total_reward(sim), 5.0 * F[2][0]);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_TIME), 0.0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* An action that exactly fits the time left also ends the day without effect
       (docs/model.md: the day ends when tau >= T). Day 2 h: two pictures leave 1 h,
       the 1 h spectrometer run brings no data. */
    m = TEST_MODEL({"day_length", 2.0});
    sim = new_sim(m, 1);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_SPECTROMETER, 1), 5.0 * F[2][0]);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_SPECTROMETER), 0.0);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_TIME), 0.0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* A wait past the end. */
    m = TEST_MODEL({"day_length", 1.0}, {"wait_time", 1.5});
    sim = new_sim(m, 1);
    CHECK_DBL_EQ(test_step(sim, ROVER_ACTION_WAIT, 1), 5.0 * F[0][0]);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* When the day ends, the data of the current site count. */
static void end_of_day_credits_site(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_sim *sim = new_sim(m, 1);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
    double r = 0;
    int done = 0, waits = 0;
    while (!done) {
        CHECK_OK(rover_sim_step(sim, ROVER_ACTION_WAIT, &r, &done));
        ++waits;
        if (!done) CHECK_DBL_EQ(r, 0.0);
        assert_true(waits <= 40);
    }
    assert_int_equal(waits, 40); /* 10 h of 0.25 h waits: the 40th fits exactly and ends the day */
    CHECK_DBL_EQ(r, 5.0 * F[2][1]);
    CHECK_DBL_EQ(total_reward(sim), 5.0 * F[2][1]);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_TIME), 0.0);
    assert_int_equal(step_count(sim), 3 + (uint64_t)waits);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* A finished episode refuses every step and nothing changes. */
static void finished_episode_is_frozen(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"day_length", 1.0}, {"wait_time", 1.5});
    rover_sim *sim = new_sim(m, 1);
    test_step(sim, ROVER_ACTION_WAIT, 1);
    test_obs before = test_observe(sim);
    double total = total_reward(sim);
    uint64_t steps = step_count(sim);
    double r = 42.0;
    int done = 42;
    uint32_t n = 42;
    for (int a = 0; a < ROVER_ACTION_COUNT; ++a) {
        EXPECT_ERROR(rover_sim_step(sim, a, &r, &done), ROVER_E_STATE, "rover_sim_step");
        EXPECT_MESSAGE_HAS("reset");
    }
    EXPECT_ERROR(rover_sim_investigate(sim, &r, &done, &n), ROVER_E_STATE, "rover_sim_investigate");
    EXPECT_ERROR(rover_sim_decide(sim, ROVER_CHOICE_LEAVE, &r, &done), ROVER_E_STATE, "rover_sim_decide");
    EXPECT_ERROR(rover_sim_decide(sim, ROVER_CHOICE_INVESTIGATE, &r, &done), ROVER_E_STATE, "rover_sim_decide");
    CHECK_DBL_EQ(r, 42.0);
    assert_int_equal(done, 42);
    assert_int_equal(n, 42);
    test_obs after = test_observe(sim);
    assert_memory_equal(&before, &after, sizeof before);
    CHECK_DBL_EQ(total_reward(sim), total);
    assert_int_equal(step_count(sim), steps);
    assert_int_equal(test_is_done(sim), 1);
    /* A reset makes it usable again. */
    CHECK_OK(rover_sim_reset_next(sim));
    assert_int_equal(test_is_done(sim), 0);
    test_step(sim, ROVER_ACTION_WAIT, 1);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

static void invalid_action_changes_nothing(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_sim *sim = new_sim(m, 1);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    test_obs before = test_observe(sim);
    const int bad[] = {-1, 4, 100, -2147483647 - 1};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        double r = 7.0;
        int done = 7;
        EXPECT_ERROR(rover_sim_step(sim, bad[i], &r, &done), ROVER_E_INVALID_ARGUMENT, "action");
        CHECK_DBL_EQ(r, 7.0);
        assert_int_equal(done, 7);
        EXPECT_ERROR(rover_sim_decide(sim, bad[i] == 4 ? 2 : bad[i], &r, &done), ROVER_E_INVALID_ARGUMENT, "choice");
    }
    test_obs after = test_observe(sim);
    assert_memory_equal(&before, &after, sizeof before);
    assert_int_equal(step_count(sim), 1);
    /* NULL outputs are allowed. */
    CHECK_OK(rover_sim_step(sim, ROVER_ACTION_WAIT, NULL, NULL));
    CHECK_OK(rover_sim_investigate(sim, NULL, NULL, NULL));
    CHECK_OK(rover_sim_decide(sim, ROVER_CHOICE_LEAVE, NULL, NULL));
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

static uint32_t investigate(rover_sim *sim, double expect_reward, int expect_done) {
    double r = NAN;
    int done = -1;
    uint32_t steps = 0xFFFFFFFFu;
    uint64_t before = step_count(sim);
    CHECK_OK(rover_sim_investigate(sim, &r, &done, &steps));
    CHECK_DBL_EQ(r, expect_reward);
    assert_int_equal(done, expect_done);
    assert_int_equal(step_count(sim) - before, steps);
    return steps;
}

static void investigate_macro(void **state) {
    (void)state;
    /* Two pictures, then the spectrometer until success; the rover stays at the site. */
    rover_model *m = test_model();
    rover_sim *sim = new_sim(m, 1);
    assert_int_equal(investigate(sim, 0.0, 0), 3);
    CHECK_OBS(sim, 10.0, 6.0, 2, 0, 5, 2, 1);
    /* Nothing is left to do at this site. */
    assert_int_equal(investigate(sim, 0.0, 0), 0);
    CHECK_OBS(sim, 10.0, 6.0, 2, 0, 5, 2, 1);
    /* Pictures already taken count. */
    CHECK_OK(rover_sim_reset(sim, 1, 0));
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    assert_int_equal(investigate(sim, 0.0, 0), 2);
    CHECK_OBS(sim, 10.0, 6.0, 2, 0, 5, 2, 1);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* Storage runs out: only the pictures that fit are taken. */
    m = TEST_MODEL({"storage_capacity", 1});
    sim = new_sim(m, 1);
    assert_int_equal(investigate(sim, 0.0, 0), 2);
    CHECK_OBS(sim, 10.5, 7.0, 0, 0, 5, 1, 1);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
    m = TEST_MODEL({"storage_capacity", 0});
    sim = new_sim(m, 1);
    assert_int_equal(investigate(sim, 0.0, 0), 1);
    CHECK_OBS(sim, 11.0, 8.0, 0, 0, 5, 0, 1);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* Low battery: it waits (+1 Ah a wait here) until each action is affordable. */
    m = TEST_MODEL({"battery_initial", 1.0}, {"wait_recharge_rate", 4.0});
    sim = new_sim(m, 1);
    /* picture (b 0), wait (b 1), picture (b 0), wait, wait (b 2), spectrometer (b 0) */
    assert_int_equal(investigate(sim, 0.0, 0), 6);
    CHECK_OBS(sim, 9.25, 0.0, 2, 0, 5, 2, 1);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

static void investigate_spectrometer_limit(void **state) {
    (void)state;
    /* Failing spectrometer, at most 3 runs. */
    rover_model *m = TEST_MODEL({"spectrometer_success_easy", 0.0}, {"investigate_max_spectrometer_runs", 3});
    rover_sim *sim = new_sim(m, 1);
    assert_int_equal(investigate(sim, 0.0, 0), 5);
    CHECK_OBS(sim, 8.0, 10.0, 2, 0, 5, 2, 0); /* the third run reaches the window */
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* Waits for the battery are not runs: one run after two waits. */
    m = TEST_MODEL({"spectrometer_success_easy", 0.0}, {"investigate_max_spectrometer_runs", 1},
                   {"battery_initial", 2.0}, {"wait_recharge_rate", 4.0});
    sim = new_sim(m, 1);
    assert_int_equal(investigate(sim, 0.0, 0), 5);
    CHECK_OBS(sim, 9.5, 0.0, 2, 0, 5, 2, 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* Limit 0 is no limit: the runs go on until the day ends (here 15 runs of 0.75 h after
       two pictures; the 15th needs 0.75 h with 0.5 h left), and the site is credited. */
    m = TEST_MODEL({"spectrometer_success_easy", 0.0}, {"spectrometer_time_min", 0.75},
                   {"spectrometer_time_max", 0.75}, {"spectrometer_energy", 0.0});
    sim = new_sim(m, 1);
    assert_int_equal(investigate(sim, 5.0 * F[2][0], 1), 17);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_TIME), 0.0);
    CHECK_DBL_EQ(total_reward(sim), 5.0 * F[2][0]);
    EXPECT_ERROR(rover_sim_investigate(sim, NULL, NULL, NULL), ROVER_E_STATE, "rover_sim_investigate");
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* Runs until success: 2 + G steps, G geometric with mean 1 / p. */
static void investigate_runs_until_success(void **state) {
    (void)state;
    const double p = 0.75;
    const int n = 2000;
    rover_model *m = TEST_MODEL({"spectrometer_success_easy", p});
    rover_sim *sim = new_sim(m, 5);
    double sum = 0;
    for (int e = 0; e < n; ++e) {
        CHECK_OK(rover_sim_reset(sim, 5, (uint64_t)e));
        uint32_t steps = investigate(sim, 0.0, 0);
        assert_true(steps >= 3);
        test_obs o = test_observe(sim);
        CHECK_DBL_EQ(o.v[ROVER_OBS_SPECTROMETER], 1.0);
        CHECK_DBL_EQ(o.v[ROVER_OBS_PICTURES], 2.0);
        CHECK_DBL_EQ(o.v[ROVER_OBS_TIME], 12.0 - 1.0 - (steps - 2));
        sum += steps - 2;
    }
    double sd = sqrt(1 - p) / p;
    CHECK_NEAR(sum / n, 1 / p, 5 * sd / sqrt(n));
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

static void decide(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_sim *sim = new_sim(m, 1);
    double r = NAN;
    int done = -1;
    /* Investigate, then leave: the full site is credited, the rover is at a fresh site. */
    CHECK_OK(rover_sim_decide(sim, ROVER_CHOICE_INVESTIGATE, &r, &done));
    CHECK_DBL_EQ(r, 5.0 * F[2][1]);
    assert_int_equal(done, 0);
    assert_int_equal(step_count(sim), 4);
    test_obs o = test_observe(sim);
    CHECK_DBL_EQ(o.v[ROVER_OBS_TIME], 9.0);
    CHECK_DBL_EQ(o.v[ROVER_OBS_BATTERY], 5.0);
    CHECK_DBL_EQ(o.v[ROVER_OBS_STORAGE], 2.0);
    CHECK_DBL_EQ(o.v[ROVER_OBS_PICTURES], 0.0);
    CHECK_DBL_EQ(o.v[ROVER_OBS_SPECTROMETER], 0.0);
    /* Leave at once. */
    double imp = o.v[ROVER_OBS_IMPORTANCE];
    CHECK_OK(rover_sim_decide(sim, ROVER_CHOICE_LEAVE, &r, &done));
    CHECK_DBL_EQ(r, imp * F[0][0]);
    assert_int_equal(step_count(sim), 5);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_TIME), 8.0);
    CHECK_DBL_EQ(total_reward(sim), 5.0 * F[2][1] + imp * F[0][0]);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* Leaving with too little battery waits first (+1 Ah a wait here). */
    m = TEST_MODEL({"battery_initial", 0.5}, {"wait_recharge_rate", 4.0});
    sim = new_sim(m, 1);
    CHECK_OK(rover_sim_decide(sim, ROVER_CHOICE_LEAVE, &r, &done));
    CHECK_DBL_EQ(r, 5.0 * F[0][0]);
    assert_int_equal(step_count(sim), 2);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_TIME), 10.75);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_BATTERY), 0.5);
    rover_sim_destroy(sim);
    rover_model_destroy(m);

    /* A decision that reaches the end of the day: 2.5 h day, the drive does not fit. */
    m = TEST_MODEL({"day_length", 2.5});
    sim = new_sim(m, 1);
    CHECK_OK(rover_sim_decide(sim, ROVER_CHOICE_INVESTIGATE, &r, &done));
    assert_int_equal(done, 1);
    CHECK_DBL_EQ(r, 5.0 * F[2][1]);
    CHECK_DBL_EQ(total_reward(sim), 5.0 * F[2][1]);
    EXPECT_ERROR(rover_sim_decide(sim, ROVER_CHOICE_LEAVE, &r, &done), ROVER_E_STATE, "rover_sim_decide");
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* A stochastic variant of the explicit model. */
static rover_model *stochastic_model(void) {
    return TEST_MODEL({"picture_time_min", 0.25}, {"picture_time_max", 0.75}, {"picture_storage_probability", 0.5},
                      {"spectrometer_time_min", 0.5}, {"spectrometer_time_max", 1.5},
                      {"spectrometer_success_easy", 0.8}, {"spectrometer_success_medium", 0.5},
                      {"spectrometer_success_hard", 0.2}, {"traverse_time_min", 0.25}, {"traverse_time_max", 1.0},
                      {"battery_initial", 6.0});
}

#define TRAJ_MAX 4096
typedef struct trajectory {
    size_t n;
    double obs[TRAJ_MAX][ROVER_OBS_SIZE];
    double reward[TRAJ_MAX];
    int done[TRAJ_MAX];
} trajectory;

/* Steps with a fixed pseudo-random action sequence until the day ends. */
static void record(rover_sim *sim, uint64_t action_seed, trajectory *t) {
    memset(t, 0, sizeof *t);
    int done = 0;
    while (!done && t->n < TRAJ_MAX) {
        int a = (int)(test_rand(&action_seed) % ROVER_ACTION_COUNT);
        CHECK_OK(rover_sim_step(sim, a, &t->reward[t->n], &done));
        t->done[t->n] = done;
        CHECK_OK(rover_sim_observe(sim, t->obs[t->n], ROVER_OBS_SIZE));
        t->n++;
    }
    assert_true(done);
}

static int same_trajectory(const trajectory *a, const trajectory *b) {
    return a->n == b->n && memcmp(a->obs, b->obs, a->n * sizeof a->obs[0]) == 0 &&
           memcmp(a->reward, b->reward, a->n * sizeof(double)) == 0 && memcmp(a->done, b->done, a->n * sizeof(int)) == 0;
}

static void determinism(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    trajectory *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    assert_non_null(a);
    assert_non_null(b);
    rover_sim *s1 = new_sim(m, 42), *s2 = new_sim(m, 42);
    record(s1, 1, a);
    record(s2, 1, b);
    assert_true(same_trajectory(a, b));
    assert_true(a->n > 5);
    /* After different histories, the same (seed, episode) gives the same episode. */
    CHECK_OK(rover_sim_reset(s1, 42, 9));
    record(s1, 2, a);
    CHECK_OK(rover_sim_reset(s1, 42, 3));
    CHECK_OK(rover_sim_reset(s2, 42, 3));
    record(s1, 9, a);
    record(s2, 9, b);
    assert_true(same_trajectory(a, b));
    /* rover_sim_create(seed) is episode (seed, 0). */
    rover_sim *s3 = new_sim(m, 1234);
    CHECK_OK(rover_sim_reset(s1, 1234, 0));
    record(s1, 5, a);
    record(s3, 5, b);
    assert_true(same_trajectory(a, b));
    /* reset_next moves to the next episode of the current seed. */
    CHECK_OK(rover_sim_reset(s1, 42, 5));
    CHECK_OK(rover_sim_reset_next(s1));
    CHECK_OK(rover_sim_reset(s2, 42, 6));
    record(s1, 3, a);
    record(s2, 3, b);
    assert_true(same_trajectory(a, b));
    CHECK_OK(rover_sim_reset_next(s1)); /* from the finished episode 6: episode 7 */
    CHECK_OK(rover_sim_reset(s2, 42, 7));
    record(s1, 3, a);
    record(s2, 3, b);
    assert_true(same_trajectory(a, b));
    /* From creation: episode 1 of the creation seed. */
    rover_sim *s4 = new_sim(m, 77);
    CHECK_OK(rover_sim_reset_next(s4));
    CHECK_OK(rover_sim_reset(s2, 77, 1));
    record(s4, 4, a);
    record(s2, 4, b);
    assert_true(same_trajectory(a, b));
    /* After a reset to another seed, reset_next follows that seed. */
    CHECK_OK(rover_sim_reset(s4, 500, 10));
    CHECK_OK(rover_sim_reset_next(s4));
    CHECK_OK(rover_sim_reset(s2, 500, 11));
    record(s4, 4, a);
    record(s2, 4, b);
    assert_true(same_trajectory(a, b));
    /* Other episodes and other seeds differ. */
    CHECK_OK(rover_sim_reset(s1, 42, 0));
    CHECK_OK(rover_sim_reset(s2, 42, 1));
    record(s1, 1, a);
    record(s2, 1, b);
    assert_false(same_trajectory(a, b));
    CHECK_OK(rover_sim_reset(s2, 43, 0));
    record(s2, 1, b);
    assert_false(same_trajectory(a, b));
    free(a);
    free(b);
    rover_sim_destroy(s1);
    rover_sim_destroy(s2);
    rover_sim_destroy(s3);
    rover_sim_destroy(s4);
    rover_model_destroy(m);
}

static void observe_buffer(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_sim *sim = new_sim(m, 1);
    double buf[ROVER_OBS_SIZE + 2];
    for (int i = 0; i < ROVER_OBS_SIZE + 2; ++i) buf[i] = -7.0;
    EXPECT_ERROR(rover_sim_observe(sim, buf, ROVER_OBS_SIZE - 1), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_STATUS(rover_sim_observe(sim, buf, 0), ROVER_E_INVALID_ARGUMENT);
    for (int i = 0; i < ROVER_OBS_SIZE + 2; ++i) CHECK_DBL_EQ(buf[i], -7.0);
    CHECK_OK(rover_sim_observe(sim, buf, ROVER_OBS_SIZE + 1)); /* longer is fine */
    CHECK_DBL_EQ(buf[ROVER_OBS_TIME], 12.0);
    CHECK_DBL_EQ(buf[ROVER_OBS_SIZE], -7.0);
    CHECK_DBL_EQ(buf[ROVER_OBS_SIZE + 1], -7.0);
    EXPECT_ERROR(rover_sim_observe(sim, NULL, ROVER_OBS_SIZE), ROVER_E_INVALID_ARGUMENT, "out");
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* The same action sequence through rover_sim_step_observe(). */
static void record_fused(rover_sim *sim, uint64_t action_seed, trajectory *t) {
    memset(t, 0, sizeof *t);
    int done = 0;
    while (!done && t->n < TRAJ_MAX) {
        int a = (int)(test_rand(&action_seed) % ROVER_ACTION_COUNT);
        CHECK_OK(rover_sim_step_observe(sim, a, &t->reward[t->n], &done, t->obs[t->n], ROVER_OBS_SIZE));
        t->done[t->n] = done;
        t->n++;
    }
    assert_true(done);
}

/* Whole episodes: rewards, done flags and observations bit for bit equal to
   rover_sim_step() + rover_sim_observe(), and so are the totals and counts. */
static void step_observe_equals_step_then_observe(void **state) {
    (void)state;
    rover_model *models[2] = {stochastic_model(), NULL};
    CHECK_OK(rover_model_create(&models[1])); /* the defaults, whatever they are */
    trajectory *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    assert_non_null(a);
    assert_non_null(b);
    for (int k = 0; k < 2; ++k) {
        rover_sim *split = new_sim(models[k], 42), *fused = new_sim(models[k], 42);
        for (uint64_t episode = 0; episode < 200; ++episode) {
            if (episode > 0) {
                CHECK_OK(rover_sim_reset_next(split));
                CHECK_OK(rover_sim_reset_next(fused));
            }
            record(split, episode + 1, a);
            record_fused(fused, episode + 1, b);
            assert_true(same_trajectory(a, b));
            CHECK_DBL_EQ(total_reward(fused), total_reward(split));
            assert_int_equal(step_count(fused), step_count(split));
            assert_int_equal(test_is_done(fused), 1);
        }
        /* A mixed sequence keeps the two in step as well. */
        CHECK_OK(rover_sim_reset(split, 7, 3));
        CHECK_OK(rover_sim_reset(fused, 7, 3));
        uint64_t rs = 99;
        for (int done = 0; !done;) {
            int act = (int)(test_rand(&rs) % ROVER_ACTION_COUNT);
            double r1 = NAN, r2 = NAN;
            int d1 = -1, d2 = -1;
            test_obs o1, o2;
            CHECK_OK(rover_sim_step(split, act, &r1, &d1));
            CHECK_OK(rover_sim_observe(split, o1.v, ROVER_OBS_SIZE));
            if (test_rand(&rs) & 1) {
                CHECK_OK(rover_sim_step_observe(fused, act, &r2, &d2, o2.v, ROVER_OBS_SIZE));
            } else {
                CHECK_OK(rover_sim_step(fused, act, &r2, &d2));
                CHECK_OK(rover_sim_observe(fused, o2.v, ROVER_OBS_SIZE));
            }
            assert_memory_equal(&r1, &r2, sizeof r1);
            assert_int_equal(d1, d2);
            assert_memory_equal(&o1, &o2, sizeof o1);
            done = d1;
        }
        rover_sim_destroy(split);
        rover_sim_destroy(fused);
    }
    free(a);
    free(b);
    rover_model_destroy(models[0]);
    rover_model_destroy(models[1]);
}

/* Optional outputs: NULL reward and done; obs NULL with obs_len 0 is a plain
   step; a longer buffer gets ROVER_OBS_SIZE values and no more. */
static void step_observe_optional_outputs(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    trajectory *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    assert_non_null(a);
    assert_non_null(b);
    rover_sim *s1 = new_sim(m, 5), *s2 = new_sim(m, 5);
    record(s1, 11, a);
    uint64_t rs = 11;
    int done = 0;
    b->n = 0;
    while (!done) {
        int act = (int)(test_rand(&rs) % ROVER_ACTION_COUNT);
        CHECK_OK(rover_sim_step_observe(s2, act, NULL, NULL, NULL, 0));
        CHECK_OK(rover_sim_is_done(s2, &done));
        CHECK_OK(rover_sim_observe(s2, b->obs[b->n], ROVER_OBS_SIZE));
        b->n++;
    }
    assert_int_equal(a->n, b->n);
    assert_memory_equal(a->obs, b->obs, a->n * sizeof a->obs[0]);
    CHECK_DBL_EQ(total_reward(s2), total_reward(s1));

    CHECK_OK(rover_sim_reset(s1, 5, 1));
    CHECK_OK(rover_sim_reset(s2, 5, 1));
    double buf[ROVER_OBS_SIZE + 2];
    for (int i = 0; i < ROVER_OBS_SIZE + 2; ++i) buf[i] = -7.0;
    double r = NAN;
    CHECK_OK(rover_sim_step_observe(s2, ROVER_ACTION_PICTURE, &r, NULL, buf, ROVER_OBS_SIZE + 2));
    CHECK_DBL_EQ(r, test_step(s1, ROVER_ACTION_PICTURE, -1));
    test_obs o = test_observe(s1);
    assert_memory_equal(buf, o.v, sizeof o.v);
    CHECK_DBL_EQ(buf[ROVER_OBS_SIZE], -7.0);
    CHECK_DBL_EQ(buf[ROVER_OBS_SIZE + 1], -7.0);
    int d = -1;
    CHECK_OK(rover_sim_step_observe(s2, ROVER_ACTION_WAIT, NULL, &d, buf, ROVER_OBS_SIZE));
    assert_int_equal(d, 0);
    free(a);
    free(b);
    rover_sim_destroy(s1);
    rover_sim_destroy(s2);
    rover_model_destroy(m);
}

/* Every refusal: its status, a message naming the function and the culprit,
   no output written, and a simulator that has not moved (its episode then
   continues exactly as one that never saw the bad calls). */
static void step_observe_errors_change_nothing(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_sim *sim = new_sim(m, 3), *ref = new_sim(m, 3);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    test_step(ref, ROVER_ACTION_PICTURE, 0);
    test_obs before = test_observe(sim);
    uint64_t steps = step_count(sim);
    double total = total_reward(sim);
    double obs[ROVER_OBS_SIZE + 1];
    double r = 42.0;
    int d = 42;
    for (int i = 0; i <= ROVER_OBS_SIZE; ++i) obs[i] = -3.0;

    EXPECT_ERROR(rover_sim_step_observe(NULL, ROVER_ACTION_WAIT, &r, &d, obs, ROVER_OBS_SIZE),
                 ROVER_E_INVALID_ARGUMENT, "rover_sim_step_observe");
    EXPECT_MESSAGE_HAS("'sim'");
    const int bad_actions[] = {-1, ROVER_ACTION_COUNT, 100, -2147483647 - 1};
    for (size_t i = 0; i < sizeof bad_actions / sizeof bad_actions[0]; ++i) {
        EXPECT_ERROR(rover_sim_step_observe(sim, bad_actions[i], &r, &d, obs, ROVER_OBS_SIZE),
                     ROVER_E_INVALID_ARGUMENT, "rover_sim_step_observe");
        EXPECT_MESSAGE_HAS("action");
    }
    const size_t short_lens[] = {0, 1, ROVER_OBS_SIZE - 1};
    for (size_t i = 0; i < sizeof short_lens / sizeof short_lens[0]; ++i) {
        for (int a = 0; a < ROVER_ACTION_COUNT; ++a) {
            EXPECT_ERROR(rover_sim_step_observe(sim, a, &r, &d, obs, short_lens[i]), ROVER_E_INVALID_ARGUMENT,
                         "rover_sim_step_observe");
            EXPECT_MESSAGE_HAS("obs_len");
        }
    }
    const size_t null_lens[] = {1, ROVER_OBS_SIZE, SIZE_MAX};
    for (size_t i = 0; i < sizeof null_lens / sizeof null_lens[0]; ++i) {
        EXPECT_ERROR(rover_sim_step_observe(sim, ROVER_ACTION_WAIT, &r, &d, NULL, null_lens[i]),
                     ROVER_E_INVALID_ARGUMENT, "rover_sim_step_observe");
        EXPECT_MESSAGE_HAS("'obs'");
    }
    CHECK_DBL_EQ(r, 42.0);
    assert_int_equal(d, 42);
    for (int i = 0; i <= ROVER_OBS_SIZE; ++i) CHECK_DBL_EQ(obs[i], -3.0);
    test_obs after = test_observe(sim);
    assert_memory_equal(&before, &after, sizeof before);
    assert_int_equal(step_count(sim), steps);
    CHECK_DBL_EQ(total_reward(sim), total);

    /* No random number was drawn: the rest of the episode is the reference's. */
    trajectory *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    assert_non_null(a);
    assert_non_null(b);
    record_fused(sim, 8, a);
    record(ref, 8, b);
    assert_true(same_trajectory(a, b));
    free(a);
    free(b);

    /* A finished episode: ROVER_E_STATE, and still nothing written. */
    assert_int_equal(test_is_done(sim), 1);
    before = test_observe(sim);
    steps = step_count(sim);
    total = total_reward(sim);
    for (int act = 0; act < ROVER_ACTION_COUNT; ++act) {
        EXPECT_ERROR(rover_sim_step_observe(sim, act, &r, &d, obs, ROVER_OBS_SIZE), ROVER_E_STATE,
                     "rover_sim_step_observe");
        EXPECT_MESSAGE_HAS("reset");
        EXPECT_ERROR(rover_sim_step_observe(sim, act, &r, &d, NULL, 0), ROVER_E_STATE, "rover_sim_step_observe");
    }
    CHECK_DBL_EQ(r, 42.0);
    assert_int_equal(d, 42);
    for (int i = 0; i <= ROVER_OBS_SIZE; ++i) CHECK_DBL_EQ(obs[i], -3.0);
    after = test_observe(sim);
    assert_memory_equal(&before, &after, sizeof before);
    assert_int_equal(step_count(sim), steps);
    CHECK_DBL_EQ(total_reward(sim), total);
    /* A reset makes it usable again. */
    CHECK_OK(rover_sim_reset_next(sim));
    CHECK_OK(rover_sim_step_observe(sim, ROVER_ACTION_WAIT, &r, &d, obs, ROVER_OBS_SIZE));
    assert_int_equal(d, 0);
    rover_sim_destroy(sim);
    rover_sim_destroy(ref);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(start_state),
        cmocka_unit_test(picture),
        cmocka_unit_test(picture_storage_probability_is_used),
        cmocka_unit_test(spectrometer),
        cmocka_unit_test(spectrometer_probability_is_used),
        cmocka_unit_test(wait_recharges_outside_window),
        cmocka_unit_test(battery_full_inside_window),
        cmocka_unit_test(leave_rewards_and_moves),
        cmocka_unit_test(new_site_is_uniform),
        cmocka_unit_test(durations_are_uniform),
        cmocka_unit_test(infeasible_actions_wait),
        cmocka_unit_test(infeasible_action_draws_nothing),
        cmocka_unit_test(overlong_action_ends_day),
        cmocka_unit_test(end_of_day_credits_site),
        cmocka_unit_test(finished_episode_is_frozen),
        cmocka_unit_test(invalid_action_changes_nothing),
        cmocka_unit_test(investigate_macro),
        cmocka_unit_test(investigate_spectrometer_limit),
        cmocka_unit_test(investigate_runs_until_success),
        cmocka_unit_test(decide),
        cmocka_unit_test(determinism),
        cmocka_unit_test(observe_buffer),
        cmocka_unit_test(step_observe_equals_step_then_observe),
        cmocka_unit_test(step_observe_optional_outputs),
        cmocka_unit_test(step_observe_errors_change_nothing),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
