/* Abstractions and policies of the two-action view. */
#include "test_common.h"

static rover_abstraction *new_abstraction(const rover_model *m, uint32_t t, uint32_t b, uint32_t s, uint32_t d) {
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, t, b, s, d));
    assert_non_null(a);
    return a;
}

static size_t state_count(const rover_abstraction *a) {
    size_t n = 0;
    CHECK_OK(rover_abstraction_state_count(a, &n));
    return n;
}

static size_t index_of(const rover_abstraction *a, const double *obs) {
    size_t i = (size_t)-1;
    CHECK_OK(rover_abstraction_index(a, obs, ROVER_OBS_SIZE, &i));
    return i;
}

/* The documented formula, computed independently. */
static size_t expected_index(const double *obs, double day, double cap, int storage_cap, uint32_t T, uint32_t B,
                             uint32_t S, uint32_t D) {
    double elapsed = day - obs[ROVER_OBS_TIME];
    uint32_t t = (uint32_t)floor(elapsed * T / day);
    if (t > T - 1) t = T - 1;
    uint32_t b = (uint32_t)floor(obs[ROVER_OBS_BATTERY] * B / cap);
    if (b > B - 1) b = B - 1;
    uint32_t s = (uint32_t)(((uint64_t)obs[ROVER_OBS_STORAGE] * S) / (uint64_t)(storage_cap + 1));
    if (s > S - 1) s = S - 1;
    uint32_t d = D == 3 ? (uint32_t)obs[ROVER_OBS_DIFFICULTY] : 0;
    return ((((size_t)t * B + b) * S + s) * D + d) * 10 + (size_t)obs[ROVER_OBS_IMPORTANCE];
}

static void paper_abstraction(void **state) {
    (void)state;
    rover_model *m = test_model(); /* day 12 h */
    rover_abstraction *a = new_abstraction(m, 6, 1, 1, 1);
    assert_int_equal(state_count(a), 60);
    uint32_t bins[4] = {0, 0, 0, 0};
    CHECK_OK(rover_abstraction_bins(a, bins));
    assert_int_equal(bins[0], 6);
    assert_int_equal(bins[1], 1);
    assert_int_equal(bins[2], 1);
    assert_int_equal(bins[3], 1);
    /* Time bin 0 is the start of the day; bins are 2 h of elapsed time. */
    struct {
        double time;
        double importance;
        size_t index;
    } cases[] = {
        {12.0, 0, 0},   {12.0, 9, 9},  {10.5, 3, 3},  {10.0, 3, 13}, {10.0 + 1e-9, 3, 3},
        {6.0, 7, 37},   {2.0, 1, 51},  {1.99, 1, 51}, {0.5, 9, 59},  {0.0, 4, 54},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        double obs[ROVER_OBS_SIZE] = {cases[i].time, 3.3, 2, 1, cases[i].importance, 1, 0};
        assert_int_equal(index_of(a, obs), cases[i].index);
    }
    /* Battery, storage, difficulty, pictures and spectrometer are ignored. */
    double o1[ROVER_OBS_SIZE] = {7.0, 0.0, 0, 0, 6, 0, 0};
    double o2[ROVER_OBS_SIZE] = {7.0, 10.0, 4, 2, 6, 2, 1};
    assert_int_equal(index_of(a, o1), index_of(a, o2));
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void index_formula(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"day_length", 10.0}, {"battery_capacity", 8.0}, {"battery_initial", 8.0},
                                {"storage_capacity", 6});
    const uint32_t configs[][4] = {{6, 1, 1, 1}, {4, 5, 3, 3}, {1, 1, 1, 1}, {7, 2, 7, 3}, {1, 3, 1, 1}, {13, 1, 2, 1}};
    uint64_t rng = 99;
    for (size_t c = 0; c < sizeof configs / sizeof configs[0]; ++c) {
        const uint32_t *k = configs[c];
        rover_abstraction *a = new_abstraction(m, k[0], k[1], k[2], k[3]);
        assert_int_equal(state_count(a), (size_t)k[0] * k[1] * k[2] * k[3] * 10);
        for (int i = 0; i < 2000; ++i) {
            double obs[ROVER_OBS_SIZE];
            /* Include the ends of each range. */
            obs[ROVER_OBS_TIME] = i % 50 == 0 ? 10.0 : i % 50 == 1 ? 0.0 : 10.0 * test_uniform(&rng);
            obs[ROVER_OBS_BATTERY] = i % 40 == 0 ? 8.0 : i % 40 == 1 ? 0.0 : 8.0 * test_uniform(&rng);
            obs[ROVER_OBS_STORAGE] = (double)(test_rand(&rng) % 7);
            obs[ROVER_OBS_DIFFICULTY] = (double)(test_rand(&rng) % 3);
            obs[ROVER_OBS_IMPORTANCE] = (double)(test_rand(&rng) % 10);
            obs[ROVER_OBS_PICTURES] = (double)(test_rand(&rng) % 3);
            obs[ROVER_OBS_SPECTROMETER] = (double)(test_rand(&rng) % 2);
            size_t got = index_of(a, obs);
            size_t want = expected_index(obs, 10.0, 8.0, 6, k[0], k[1], k[2], k[3]);
            if (got != want) {
                print_error("config %u x %u x %u x %u, obs t=%.17g b=%.17g s=%g d=%g i=%g: index %zu, expected %zu\n",
                            k[0], k[1], k[2], k[3], obs[0], obs[1], obs[2], obs[3], obs[4], got, want);
                fail();
            }
            assert_true(got < state_count(a));
        }
        rover_abstraction_destroy(a);
    }
    /* Hand-checked: 4 x 5 x 3 x 3 on day 10, battery 8, storage 6. Time 7.4 left
       (elapsed 2.6: bin 1), battery 3.3 (bin 2), storage 5 (bin 2), hard (2), importance 8. */
    rover_abstraction *a = new_abstraction(m, 4, 5, 3, 3);
    double obs[ROVER_OBS_SIZE] = {7.4, 3.3, 5, 2, 8, 0, 0};
    assert_int_equal(index_of(a, obs), ((((1 * 5 + 2) * 3 + 2) * 3 + 2) * 10) + 8);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void index_domain_errors(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_abstraction *a = new_abstraction(m, 6, 2, 5, 3);
    const double good[ROVER_OBS_SIZE] = {6.0, 5.0, 2, 1, 5, 1, 0};
    struct {
        int field;
        double value;
    } bad[] = {
        {ROVER_OBS_TIME, 12.5},       {ROVER_OBS_TIME, -0.1},      {ROVER_OBS_TIME, NAN},
        {ROVER_OBS_TIME, INFINITY},   {ROVER_OBS_BATTERY, 10.5},   {ROVER_OBS_BATTERY, -1e-9},
        {ROVER_OBS_BATTERY, NAN},     {ROVER_OBS_STORAGE, 5},      {ROVER_OBS_STORAGE, 1.5},
        {ROVER_OBS_STORAGE, -1},      {ROVER_OBS_DIFFICULTY, 3},   {ROVER_OBS_DIFFICULTY, 0.5},
        {ROVER_OBS_IMPORTANCE, 10},   {ROVER_OBS_IMPORTANCE, 2.5}, {ROVER_OBS_IMPORTANCE, -1},
        {ROVER_OBS_PICTURES, 3},      {ROVER_OBS_PICTURES, 0.5},   {ROVER_OBS_SPECTROMETER, 2},
        {ROVER_OBS_SPECTROMETER, 0.5}, {ROVER_OBS_IMPORTANCE, NAN},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        double obs[ROVER_OBS_SIZE];
        memcpy(obs, good, sizeof obs);
        obs[bad[i].field] = bad[i].value;
        size_t out = 12345;
        char field[16];
        snprintf(field, sizeof field, "obs[%d]", bad[i].field);
        EXPECT_ERROR(rover_abstraction_index(a, obs, ROVER_OBS_SIZE, &out), ROVER_E_INVALID_ARGUMENT, field);
        assert_int_equal(out, 12345);
    }
    size_t out = 12345;
    EXPECT_ERROR(rover_abstraction_index(a, good, ROVER_OBS_SIZE - 1, &out), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_abstraction_index(a, NULL, ROVER_OBS_SIZE, &out), ROVER_E_INVALID_ARGUMENT, "obs");
    assert_int_equal(out, 12345);
    CHECK_OK(rover_abstraction_index(a, good, ROVER_OBS_SIZE, &out));
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void abstraction_create_errors(void **state) {
    (void)state;
    rover_model *m = test_model(); /* storage 4: at most 5 storage bins */
    rover_abstraction *a = (rover_abstraction *)&a;
    EXPECT_ERROR(rover_abstraction_create(&a, m, 0, 1, 1, 1), ROVER_E_INVALID_ARGUMENT, "time_bins");
    EXPECT_ERROR(rover_abstraction_create(&a, m, ROVER_MAX_BINS + 1, 1, 1, 1), ROVER_E_INVALID_ARGUMENT, "time_bins");
    EXPECT_ERROR(rover_abstraction_create(&a, m, 6, 0, 1, 1), ROVER_E_INVALID_ARGUMENT, "battery_bins");
    EXPECT_ERROR(rover_abstraction_create(&a, m, 6, ROVER_MAX_BINS + 1, 1, 1), ROVER_E_INVALID_ARGUMENT,
                 "battery_bins");
    EXPECT_ERROR(rover_abstraction_create(&a, m, 6, 1, 0, 1), ROVER_E_INVALID_ARGUMENT, "storage_bins");
    EXPECT_ERROR(rover_abstraction_create(&a, m, 6, 1, 6, 1), ROVER_E_INVALID_ARGUMENT, "storage_bins");
    EXPECT_ERROR(rover_abstraction_create(&a, m, 6, 1, 1, 0), ROVER_E_INVALID_ARGUMENT, "difficulty_bins");
    EXPECT_ERROR(rover_abstraction_create(&a, m, 6, 1, 1, 2), ROVER_E_INVALID_ARGUMENT, "difficulty_bins");
    EXPECT_ERROR(rover_abstraction_create(&a, m, 6, 1, 1, 4), ROVER_E_INVALID_ARGUMENT, "difficulty_bins");
    EXPECT_ERROR(rover_abstraction_create(&a, m, UINT32_MAX, 1, 1, 1), ROVER_E_INVALID_ARGUMENT, "time_bins");
    EXPECT_ERROR(rover_abstraction_create(&a, NULL, 6, 1, 1, 1), ROVER_E_INVALID_ARGUMENT, "model");
    EXPECT_ERROR(rover_abstraction_create(NULL, m, 6, 1, 1, 1), ROVER_E_INVALID_ARGUMENT, "out");
    /* The state limit: 1000 * 1000 * 10 fits, 1000 * 1001 * 10 does not. */
    EXPECT_ERROR(rover_abstraction_create(&a, m, ROVER_MAX_BINS, ROVER_MAX_BINS, 1, 1), ROVER_E_LIMIT, "states");
    EXPECT_ERROR(rover_abstraction_create(&a, m, 1000, 1001, 1, 1), ROVER_E_LIMIT, "states");
    EXPECT_ERROR(rover_abstraction_create(&a, m, 1024, 1024, 5, 3), ROVER_E_LIMIT, "states");
    assert_true(a == (rover_abstraction *)&a);
    rover_abstraction *big = new_abstraction(m, 1000, 1000, 1, 1);
    assert_int_equal(state_count(big), 1000u * 1000u * 10u);
    assert_true(state_count(big) <= ROVER_MAX_ABSTRACT_STATES);
    rover_abstraction_destroy(big);
    rover_abstraction *edge = new_abstraction(m, 6, ROVER_MAX_BINS, 5, 3);
    rover_abstraction_destroy(edge);
    rover_model_destroy(m);
    /* storage_capacity 0: one storage bin only. */
    m = TEST_MODEL({"storage_capacity", 0});
    EXPECT_ERROR(rover_abstraction_create(&a, m, 6, 1, 2, 1), ROVER_E_INVALID_ARGUMENT, "storage_bins");
    rover_abstraction_destroy(new_abstraction(m, 6, 1, 1, 1));
    rover_model_destroy(m);
}

/* The index of a simulator's state is that of its observation. */
static void index_sim_matches_observation(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"traverse_time_min", 0.25}, {"picture_storage_probability", 0.5},
                                {"spectrometer_success_easy", 0.5});
    rover_abstraction *a = new_abstraction(m, 5, 3, 2, 3);
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 8));
    uint64_t rng = 5;
    int done = 0, steps = 0;
    while (!done) {
        test_obs o = test_observe(sim);
        size_t i1 = 0, i2 = 1;
        CHECK_OK(rover_abstraction_index_sim(a, sim, &i1));
        CHECK_OK(rover_abstraction_index(a, o.v, ROVER_OBS_SIZE, &i2));
        assert_int_equal(i1, i2);
        CHECK_OK(rover_sim_step(sim, (int)(test_rand(&rng) % 4), NULL, &done));
        ++steps;
    }
    assert_true(steps > 10);
    /* A simulator of a model with other ranges does not fit. */
    rover_model *other = TEST_MODEL({"day_length", 11.0});
    rover_sim *s2 = NULL;
    CHECK_OK(rover_sim_create(&s2, other, 1));
    size_t out = 777;
    EXPECT_ERROR(rover_abstraction_index_sim(a, s2, &out), ROVER_E_MISMATCH, "rover_abstraction_index_sim");
    assert_int_equal(out, 777);
    rover_sim_destroy(s2);
    rover_sim_destroy(sim);
    rover_model_destroy(other);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static int choose(const rover_policy *p, const rover_sim *sim) {
    int c = -1;
    CHECK_OK(rover_policy_choose(p, sim, &c));
    assert_true(c == ROVER_CHOICE_LEAVE || c == ROVER_CHOICE_INVESTIGATE);
    return c;
}

static void threshold_policy(void **state) {
    (void)state;
    for (int imp = 0; imp <= 9; ++imp) {
        rover_model *m = TEST_MODEL({"start_importance", imp});
        rover_sim *sim = NULL;
        CHECK_OK(rover_sim_create(&sim, m, 1));
        for (int k = 0; k <= 10; ++k) {
            rover_policy *p = NULL;
            CHECK_OK(rover_policy_create_threshold(&p, k));
            assert_int_equal(choose(p, sim), imp >= k ? ROVER_CHOICE_INVESTIGATE : ROVER_CHOICE_LEAVE);
            int kind = -1;
            CHECK_OK(rover_policy_kind_get(p, &kind));
            assert_int_equal(kind, ROVER_POLICY_THRESHOLD);
            size_t n = 99;
            CHECK_OK(rover_policy_state_count(p, &n));
            assert_int_equal(n, 0);
            int32_t th[3] = {-1, -1, -1};
            size_t tb = 0;
            CHECK_OK(rover_policy_thresholds(p, th, 1, &tb));
            assert_int_equal(tb, 1);
            assert_int_equal(th[0], k);
            assert_int_equal(th[1], -1);
            int32_t table[60];
            EXPECT_ERROR(rover_policy_table(p, table, 60), ROVER_E_INVALID_ARGUMENT, "tabular");
            rover_abstraction *a = (rover_abstraction *)&a;
            EXPECT_ERROR(rover_policy_abstraction(p, &a), ROVER_E_INVALID_ARGUMENT, "threshold");
            assert_true(a == (rover_abstraction *)&a);
            rover_policy_destroy(p);
        }
        rover_sim_destroy(sim);
        rover_model_destroy(m);
    }
    rover_policy *p = (rover_policy *)&p;
    EXPECT_ERROR(rover_policy_create_threshold(&p, -1), ROVER_E_INVALID_ARGUMENT, "threshold");
    EXPECT_ERROR(rover_policy_create_threshold(&p, 11), ROVER_E_INVALID_ARGUMENT, "threshold");
    assert_true(p == (rover_policy *)&p);
}

static void tabular_policy(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"traverse_time_min", 0.25}, {"spectrometer_success_easy", 0.5},
                                {"spectrometer_success_medium", 0.5}, {"spectrometer_success_hard", 0.5});
    rover_abstraction *a = new_abstraction(m, 6, 1, 1, 1);
    int32_t table[60], copy[60];
    uint64_t rng = 17;
    for (int i = 0; i < 60; ++i) table[i] = (int32_t)(test_rand(&rng) & 1);
    rover_policy *p = NULL;
    CHECK_OK(rover_policy_create_tabular(&p, a, table, 60));
    int kind = -1;
    CHECK_OK(rover_policy_kind_get(p, &kind));
    assert_int_equal(kind, ROVER_POLICY_TABULAR);
    size_t n = 0;
    CHECK_OK(rover_policy_state_count(p, &n));
    assert_int_equal(n, 60);
    /* The table is copied: changing the caller's array later changes nothing. */
    int32_t saved[60];
    memcpy(saved, table, sizeof table);
    for (int i = 0; i < 60; ++i) table[i] ^= 1;
    CHECK_OK(rover_policy_table(p, copy, 60));
    assert_memory_equal(copy, saved, sizeof saved);
    int32_t big[61];
    big[60] = -5;
    CHECK_OK(rover_policy_table(p, big, 61));
    assert_int_equal(big[60], -5);
    EXPECT_ERROR(rover_policy_table(p, copy, 59), ROVER_E_INVALID_ARGUMENT, "len");
    /* Its choice in every visited state is its table entry. */
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 3));
    int decisions = 0;
    for (uint64_t e = 0; e < 50; ++e) {
        CHECK_OK(rover_sim_reset(sim, 3, e));
        int done = 0;
        while (!done) {
            size_t s = 0;
            CHECK_OK(rover_abstraction_index_sim(a, sim, &s));
            int c = choose(p, sim);
            assert_int_equal(c, saved[s]);
            CHECK_OK(rover_sim_decide(sim, c, NULL, &done));
            ++decisions;
        }
    }
    assert_true(decisions > 200);
    /* The abstraction can be read back. */
    rover_abstraction *back = NULL;
    CHECK_OK(rover_policy_abstraction(p, &back));
    uint32_t bins[4];
    CHECK_OK(rover_abstraction_bins(back, bins));
    assert_int_equal(bins[0], 6);
    assert_int_equal(state_count(back), 60);
    rover_abstraction_destroy(back);
    rover_policy_destroy(p);

    /* Wrong lengths and values that are not choices. */
    p = (rover_policy *)&p;
    EXPECT_ERROR(rover_policy_create_tabular(&p, a, saved, 59), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_policy_create_tabular(&p, a, big, 61), ROVER_E_INVALID_ARGUMENT, "len");
    int32_t bad[60];
    memcpy(bad, saved, sizeof bad);
    bad[7] = 2;
    EXPECT_ERROR(rover_policy_create_tabular(&p, a, bad, 60), ROVER_E_INVALID_ARGUMENT, "choices[7]");
    bad[7] = -1;
    EXPECT_ERROR(rover_policy_create_tabular(&p, a, bad, 60), ROVER_E_INVALID_ARGUMENT, "choices[7]");
    EXPECT_ERROR(rover_policy_create_tabular(&p, a, NULL, 60), ROVER_E_INVALID_ARGUMENT, "choices");
    EXPECT_ERROR(rover_policy_create_tabular(&p, NULL, saved, 60), ROVER_E_INVALID_ARGUMENT, "abstraction");
    assert_true(p == (rover_policy *)&p);
    rover_sim_destroy(sim);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/* Lowest importance investigated in each time bin. */
static void thresholds_per_time_bin(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_abstraction *a = new_abstraction(m, 6, 1, 1, 1);
    const int32_t want[6] = {3, 4, 10, 0, 9, 7};
    int32_t table[60];
    for (int t = 0; t < 6; ++t) {
        for (int i = 0; i < 10; ++i) table[t * 10 + i] = i >= want[t];
    }
    table[5 * 10 + 9] = 0; /* bin 5 investigates only importance 7 and 8: still 7 */
    rover_policy *p = NULL;
    CHECK_OK(rover_policy_create_tabular(&p, a, table, 60));
    int32_t got[7] = {-1, -1, -1, -1, -1, -1, -1};
    size_t tb = 0;
    CHECK_OK(rover_policy_thresholds(p, got, 7, &tb));
    assert_int_equal(tb, 6);
    assert_memory_equal(got, want, sizeof want);
    assert_int_equal(got[6], -1);
    CHECK_OK(rover_policy_thresholds(p, got, 6, NULL));
    EXPECT_ERROR(rover_policy_thresholds(p, got, 5, &tb), ROVER_E_INVALID_ARGUMENT, "len");
    EXPECT_ERROR(rover_policy_thresholds(p, NULL, 6, &tb), ROVER_E_INVALID_ARGUMENT, "out");
    rover_policy_destroy(p);
    rover_abstraction_destroy(a);

    /* With battery and difficulty bins, the state with the other bins 0 is read. */
    a = new_abstraction(m, 3, 2, 1, 3);
    assert_int_equal(state_count(a), 180);
    int32_t t2[180];
    for (int i = 0; i < 180; ++i) t2[i] = 1; /* investigate everything ... */
    const int32_t want2[3] = {6, 2, 10};
    for (int t = 0; t < 3; ++t) {
        size_t base = (size_t)t * 2 * 3 * 10; /* battery bin 0, difficulty 0 */
        for (int i = 0; i < 10; ++i) t2[base + i] = i >= want2[t];
    }
    CHECK_OK(rover_policy_create_tabular(&p, a, t2, 180));
    CHECK_OK(rover_policy_thresholds(p, got, 3, &tb));
    assert_int_equal(tb, 3);
    assert_memory_equal(got, want2, sizeof want2);
    rover_policy_destroy(p);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

typedef struct callback_data {
    int threshold;
    long calls;
    int bad_value; /* returned when importance is 9, if non-zero */
    const rover_abstraction *abstraction;
    int index_mismatch;
    int size_mismatch;
} callback_data;

static int callback(const double *obs, size_t obs_len, size_t abstract_state, void *user_data) {
    callback_data *d = user_data;
    d->calls++;
    if (obs_len != ROVER_OBS_SIZE) d->size_mismatch++;
    size_t idx = 0;
    if (rover_abstraction_index(d->abstraction, obs, obs_len, &idx) != ROVER_OK || idx != abstract_state) {
        d->index_mismatch++;
    }
    if (d->bad_value && obs[ROVER_OBS_IMPORTANCE] == 9) return d->bad_value;
    return obs[ROVER_OBS_IMPORTANCE] >= d->threshold ? ROVER_CHOICE_INVESTIGATE : ROVER_CHOICE_LEAVE;
}

static void callback_policy(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"traverse_time_min", 0.25}, {"spectrometer_success_easy", 0.5},
                                {"spectrometer_success_medium", 0.5}, {"spectrometer_success_hard", 0.25});
    rover_abstraction *a = new_abstraction(m, 6, 2, 1, 3);
    callback_data d = {5, 0, 0, a, 0, 0};
    rover_policy *cb = NULL, *th = NULL;
    CHECK_OK(rover_policy_create_callback(&cb, a, callback, &d));
    CHECK_OK(rover_policy_create_threshold(&th, 5));
    int kind = -1;
    CHECK_OK(rover_policy_kind_get(cb, &kind));
    assert_int_equal(kind, ROVER_POLICY_CALLBACK);
    size_t n = 0;
    CHECK_OK(rover_policy_state_count(cb, &n));
    assert_int_equal(n, 360);
    int32_t th_out[6];
    EXPECT_ERROR(rover_policy_thresholds(cb, th_out, 6, NULL), ROVER_E_INVALID_ARGUMENT, "callback");
    int32_t tab[360];
    EXPECT_ERROR(rover_policy_table(cb, tab, 360), ROVER_E_INVALID_ARGUMENT, "tabular");

    /* The same decisions as the threshold policy: the same returns, bit for bit. */
    const uint64_t episodes = 300;
    double r1[300], r2[300];
    rover_summary s1, s2;
    CHECK_OK(rover_evaluate(m, cb, episodes, 9, 1, &s1, r1, episodes));
    CHECK_OK(rover_evaluate(m, th, episodes, 9, 1, &s2, r2, episodes));
    assert_memory_equal(r1, r2, sizeof r1);
    assert_memory_equal(&s1, &s2, sizeof s1);
    assert_int_equal(d.index_mismatch, 0);
    assert_int_equal(d.size_mismatch, 0);
    /* One call per decision: count the decisions by replaying. */
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 9));
    long decisions = 0;
    for (uint64_t e = 0; e < episodes; ++e) {
        CHECK_OK(rover_sim_reset(sim, 9, e));
        int done = 0;
        while (!done) {
            CHECK_OK(rover_sim_decide(sim, choose(th, sim), NULL, &done));
            ++decisions;
        }
    }
    assert_int_equal(d.calls, decisions);
    /* rover_policy_choose calls it too. */
    long before = d.calls;
    CHECK_OK(rover_sim_reset(sim, 9, 0));
    (void)choose(cb, sim);
    assert_int_equal(d.calls, before + 1);
    rover_policy_destroy(cb);

    /* A callback returning something else stops the evaluation with ROVER_E_CALLBACK. */
    const int bad_values[] = {2, -1, 1000};
    for (size_t b = 0; b < sizeof bad_values / sizeof bad_values[0]; ++b) {
        callback_data bd = {5, 0, bad_values[b], a, 0, 0};
        CHECK_OK(rover_policy_create_callback(&cb, a, callback, &bd));
        rover_summary untouched;
        memset(&untouched, 0xAB, sizeof untouched);
        rover_summary s = untouched;
        EXPECT_ERROR(rover_evaluate(m, cb, 200, 9, 1, &s, NULL, 0), ROVER_E_CALLBACK, "rover_evaluate");
        char val[16];
        snprintf(val, sizeof val, "%d", bad_values[b]);
        EXPECT_MESSAGE_HAS(val);
        assert_memory_equal(&s, &untouched, sizeof s);
        rover_policy_destroy(cb);
    }
    /* rover_policy_choose reports it as well: find a site of importance 9. */
    callback_data bd = {5, 0, 7, a, 0, 0};
    CHECK_OK(rover_policy_create_callback(&cb, a, callback, &bd));
    int found = 0;
    for (uint64_t e = 0; e < 200 && !found; ++e) {
        CHECK_OK(rover_sim_reset(sim, 9, e));
        int done = 0;
        while (!done && !found) {
            if (test_obs_get(sim, ROVER_OBS_IMPORTANCE) == 9) {
                int c = 42;
                EXPECT_ERROR(rover_policy_choose(cb, sim, &c), ROVER_E_CALLBACK, "rover_policy_choose");
                assert_int_equal(c, 42);
                found = 1;
            } else {
                CHECK_OK(rover_sim_decide(sim, ROVER_CHOICE_LEAVE, NULL, &done));
            }
        }
    }
    assert_true(found);
    rover_policy_destroy(cb);

    rover_policy *p = (rover_policy *)&p;
    EXPECT_ERROR(rover_policy_create_callback(&p, a, NULL, &d), ROVER_E_INVALID_ARGUMENT, "fn");
    EXPECT_ERROR(rover_policy_create_callback(&p, NULL, callback, &d), ROVER_E_INVALID_ARGUMENT, "abstraction");
    assert_true(p == (rover_policy *)&p);
    rover_sim_destroy(sim);
    rover_policy_destroy(th);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static int stateless_callback(const double *obs, size_t obs_len, size_t abstract_state, void *user_data) {
    (void)obs_len;
    (void)abstract_state;
    (void)user_data;
    return obs[ROVER_OBS_IMPORTANCE] >= 4 ? ROVER_CHOICE_INVESTIGATE : ROVER_CHOICE_LEAVE;
}

static int failing_callback(const double *obs, size_t obs_len, size_t abstract_state, void *user_data) {
    (void)obs_len;
    (void)abstract_state;
    (void)user_data;
    return obs[ROVER_OBS_IMPORTANCE] == 8 ? 3 : ROVER_CHOICE_LEAVE;
}

static void callback_policy_threads(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"traverse_time_min", 0.25}, {"spectrometer_success_easy", 0.5});
    rover_abstraction *a = new_abstraction(m, 6, 1, 1, 1);
    rover_policy *cb = NULL, *th = NULL, *bad = NULL;
    CHECK_OK(rover_policy_create_callback(&cb, a, stateless_callback, NULL));
    CHECK_OK(rover_policy_create_threshold(&th, 4));
    CHECK_OK(rover_policy_create_callback(&bad, a, failing_callback, NULL));
    rover_summary s1, s2;
    CHECK_OK(rover_evaluate(m, cb, 3000, 4, 3, &s1, NULL, 0));
    CHECK_OK(rover_evaluate(m, th, 3000, 4, 1, &s2, NULL, 0));
    assert_memory_equal(&s1, &s2, sizeof s1);
    rover_summary s = s1;
    EXPECT_ERROR(rover_evaluate(m, bad, 3000, 4, 3, &s, NULL, 0), ROVER_E_CALLBACK, "rover_evaluate");
    assert_memory_equal(&s, &s1, sizeof s);
    rover_policy_destroy(cb);
    rover_policy_destroy(th);
    rover_policy_destroy(bad);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/* A policy made for a model with other ranges does not fit. */
static void abstraction_mismatch(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_abstraction *a = new_abstraction(m, 6, 1, 1, 1);
    int32_t table[60];
    for (int i = 0; i < 60; ++i) table[i] = i % 10 >= 4;
    rover_policy *tab = NULL, *cb = NULL;
    CHECK_OK(rover_policy_create_tabular(&tab, a, table, 60));
    CHECK_OK(rover_policy_create_callback(&cb, a, stateless_callback, NULL));
    rover_summary s;
    CHECK_OK(rover_evaluate(m, tab, 10, 1, 1, &s, NULL, 0));
    const test_kv others[] = {{"day_length", 10.0}, {"battery_capacity", 11.0}, {"storage_capacity", 3}};
    for (size_t i = 0; i < sizeof others / sizeof others[0]; ++i) {
        rover_model *o = test_model_kv(&others[i], 1);
        rover_summary untouched;
        memset(&untouched, 0x5A, sizeof untouched);
        s = untouched;
        EXPECT_ERROR(rover_evaluate(o, tab, 10, 1, 1, &s, NULL, 0), ROVER_E_MISMATCH, "rover_evaluate");
        assert_memory_equal(&s, &untouched, sizeof s);
        EXPECT_ERROR(rover_evaluate(o, cb, 10, 1, 1, &s, NULL, 0), ROVER_E_MISMATCH, "rover_evaluate");
        rover_sim *sim = NULL;
        CHECK_OK(rover_sim_create(&sim, o, 1));
        int c = 42;
        EXPECT_ERROR(rover_policy_choose(tab, sim, &c), ROVER_E_MISMATCH, "rover_policy_choose");
        assert_int_equal(c, 42);
        rover_sim_destroy(sim);
        rover_model_destroy(o);
    }
    /* Other parameters do not matter to the abstraction. */
    rover_model *o = TEST_MODEL({"picture_energy", 0.5}, {"wait_time", 0.5});
    CHECK_OK(rover_evaluate(o, tab, 10, 1, 1, &s, NULL, 0));
    rover_model_destroy(o);
    /* A threshold policy has no abstraction: it fits every model. */
    rover_policy *th = NULL;
    CHECK_OK(rover_policy_create_threshold(&th, 3));
    o = TEST_MODEL({"day_length", 10.0});
    CHECK_OK(rover_evaluate(o, th, 10, 1, 1, &s, NULL, 0));
    rover_model_destroy(o);
    rover_policy_destroy(th);
    rover_policy_destroy(tab);
    rover_policy_destroy(cb);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_abstraction),
        cmocka_unit_test(index_formula),
        cmocka_unit_test(index_domain_errors),
        cmocka_unit_test(abstraction_create_errors),
        cmocka_unit_test(index_sim_matches_observation),
        cmocka_unit_test(threshold_policy),
        cmocka_unit_test(tabular_policy),
        cmocka_unit_test(thresholds_per_time_bin),
        cmocka_unit_test(callback_policy),
        cmocka_unit_test(callback_policy_threads),
        cmocka_unit_test(abstraction_mismatch),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
