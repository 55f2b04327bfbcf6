/*
 * The model variants (docs/model.md, "Variants"), rule by rule: several
 * candidate sites, and a hidden difficulty with its indication and belief,
 * through the stable calls and the experimental ones (rover-mdp/variants.h).
 * The draws to the letter are checked against the pure-Python reference
 * (tests/reference, the "choose" trace); here each rule is checked on its own.
 */
#define ROVER_MDP_EXPERIMENTAL
#include "test_common.h"

#include <rover-mdp/experimental.h>

static rover_sim *new_sim(const rover_model *m, uint64_t seed) {
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, seed));
    return sim;
}

static uint64_t fingerprint(const rover_model *m) {
    uint64_t f = 0;
    CHECK_OK(rover_model_fingerprint(m, &f));
    return f;
}

static size_t read_candidates(const rover_sim *sim, double *c) {
    size_t n = 0;
    CHECK_OK(rover_sim_candidates(sim, c, ROVER_MAX_CANDIDATES * ROVER_CANDIDATE_SIZE, &n));
    return n;
}

static int departs(rover_sim *sim) {
    int departed = -1, done = -1;
    double r = NAN;
    CHECK_OK(rover_sim_depart(sim, &departed, &r, &done));
    return departed;
}

/* Drives of 0.5 to 1 h (so the candidates differ in traversal time), 1 Ah/h. */
#define VARIED_DRIVES {"traverse_time_min", 0.5}, {"traverse_time_max", 1.0}

static void parameters_and_ranges(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    double v = NAN;
    CHECK_OK(rover_model_get(m, "candidate_sites", &v));
    CHECK_DBL_EQ(v, 1.0);
    CHECK_OK(rover_model_get(m, "hidden_difficulty", &v));
    CHECK_DBL_EQ(v, 0.0);
    CHECK_OK(rover_model_get(m, "candidate_importance_correlation", &v));
    CHECK_DBL_EQ(v, 0.0);
    EXPECT_ERROR(rover_model_set(m, "candidate_sites", 0), ROVER_E_INVALID_ARGUMENT, "candidate_sites");
    EXPECT_ERROR(rover_model_set(m, "candidate_sites", ROVER_MAX_CANDIDATES + 1), ROVER_E_INVALID_ARGUMENT,
                 "candidate_sites");
    EXPECT_ERROR(rover_model_set(m, "candidate_sites", 2.5), ROVER_E_INVALID_ARGUMENT, "integer");
    EXPECT_ERROR(rover_model_set(m, "hidden_difficulty", 2), ROVER_E_INVALID_ARGUMENT, "hidden_difficulty");
    EXPECT_ERROR(rover_model_set(m, "hidden_difficulty", 0.5), ROVER_E_INVALID_ARGUMENT, "integer");
    EXPECT_ERROR(rover_model_set(m, "candidate_importance_correlation", 1.5), ROVER_E_INVALID_ARGUMENT,
                 "candidate_importance_correlation");
    EXPECT_ERROR(rover_model_set(m, "difficulty_indication_accuracy", -0.1), ROVER_E_INVALID_ARGUMENT,
                 "difficulty_indication_accuracy");
    for (int k = 1; k <= ROVER_MAX_CANDIDATES; ++k) CHECK_OK(rover_model_set(m, "candidate_sites", k));
    rover_model_destroy(m);
}

/* The same rule for the JSON dump: a default model's file is release 1.1's
   (which a 1.1 library can read); a variant's names its parameters and
   reads back to the same model. */
static void dump_names_variants_only_when_set(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    char buf[8192];
    size_t need = 0;
    CHECK_OK(rover_model_to_json(m, buf, sizeof buf, &need));
    assert_null(strstr(buf, "candidate_sites"));
    assert_null(strstr(buf, "hidden_difficulty"));
    assert_null(strstr(buf, "difficulty_indication_accuracy"));
    assert_non_null(strstr(buf, "investigate_max_spectrometer_runs"));
    CHECK_OK(rover_model_set(m, "candidate_sites", 4));
    CHECK_OK(rover_model_to_json(m, buf, sizeof buf, &need));
    assert_non_null(strstr(buf, "\"candidate_sites\": 4"));
    assert_null(strstr(buf, "hidden_difficulty"));
    rover_model *back = NULL;
    CHECK_OK(rover_model_create_from_json(&back, buf, strlen(buf)));
    uint64_t f1 = 0, f2 = 0;
    CHECK_OK(rover_model_fingerprint(m, &f1));
    CHECK_OK(rover_model_fingerprint(back, &f2));
    assert_true(f1 == f2);
    rover_model_destroy(back);
    rover_model_destroy(m);
}

/* The variant parameters enter the fingerprint only when they differ from
   their default: the default model keeps release 1.1's fingerprint. */
static void fingerprint_unchanged_at_defaults(void **state) {
    (void)state;
    static const struct {
        const char *name;
        double other;
    } P[] = {{"candidate_sites", 4},
             {"candidate_importance_correlation", 0.25},
             {"hidden_difficulty", 1},
             {"difficulty_indication_accuracy", 0.9}};
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    const uint64_t base = fingerprint(m);
    assert_true(base == 0xaaf46f4a1833ab56ull);
    uint64_t seen[4];
    for (size_t i = 0; i < 4; ++i) {
        double def = NAN;
        CHECK_OK(rover_model_get(m, P[i].name, &def));
        CHECK_OK(rover_model_set(m, P[i].name, def)); /* named explicitly at its default */
        assert_true(fingerprint(m) == base);
        CHECK_OK(rover_model_set(m, P[i].name, P[i].other));
        seen[i] = fingerprint(m);
        assert_true(seen[i] != base);
        for (size_t j = 0; j < i; ++j) assert_true(seen[j] != seen[i]);
        CHECK_OK(rover_model_set(m, P[i].name, def));
        assert_true(fingerprint(m) == base);
    }
    rover_model_destroy(m);
}

/* Candidate 0 is drawn first, with the base model's three draws: with the same
   stream, K = 3's candidate 0 is K = 1's next site. */
static void candidate_zero_is_the_base_next_site(void **state) {
    (void)state;
    rover_model *m1 = TEST_MODEL(VARIED_DRIVES);
    rover_model *m3 = TEST_MODEL(VARIED_DRIVES, {"candidate_sites", 3});
    for (uint64_t e = 0; e < 200; ++e) {
        rover_sim *a = new_sim(m1, 42), *b = new_sim(m3, 42);
        CHECK_OK(rover_sim_reset(a, 42, e));
        CHECK_OK(rover_sim_reset(b, 42, e));
        test_step(a, ROVER_ACTION_LEAVE, 0);
        assert_int_equal(departs(b), 1);
        double c[ROVER_MAX_CANDIDATES * ROVER_CANDIDATE_SIZE];
        assert_int_equal(read_candidates(b, c), 3);
        test_obs o = test_observe(a);
        CHECK_DBL_EQ(c[ROVER_CANDIDATE_IMPORTANCE], o.v[ROVER_OBS_IMPORTANCE]);
        CHECK_DBL_EQ(c[ROVER_CANDIDATE_DIFFICULTY], o.v[ROVER_OBS_DIFFICULTY]);
        CHECK_DBL_EQ(12.0 - c[ROVER_CANDIDATE_TRAVERSE_TIME], o.v[ROVER_OBS_TIME]);
        for (int k = 0; k < 3; ++k) {
            const double *x = c + k * ROVER_CANDIDATE_SIZE;
            assert_true(x[ROVER_CANDIDATE_IMPORTANCE] >= 0 && x[ROVER_CANDIDATE_IMPORTANCE] <= 9);
            assert_true(x[ROVER_CANDIDATE_DIFFICULTY] >= 0 && x[ROVER_CANDIDATE_DIFFICULTY] <= 2);
            assert_true(x[ROVER_CANDIDATE_TRAVERSE_TIME] >= 0.5 && x[ROVER_CANDIDATE_TRAVERSE_TIME] <= 1.0);
        }
        rover_sim_destroy(a);
        rover_sim_destroy(b);
    }
    rover_model_destroy(m1);
    rover_model_destroy(m3);
}

/* rover_sim_step(LEAVE) drives to the most important candidate, the lowest
   index among equals: the same as departing and choosing that one. */
static void leave_drives_to_the_default_candidate(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL(VARIED_DRIVES, {"candidate_sites", 4});
    int ties = 0;
    for (uint64_t e = 0; e < 100; ++e) {
        rover_sim *a = new_sim(m, 7), *b = new_sim(m, 7);
        CHECK_OK(rover_sim_reset(a, 7, e));
        CHECK_OK(rover_sim_reset(b, 7, e));
        for (int leg = 0; leg < 5 && !test_is_done(a); ++leg) {
            int done_a = -1, done_b = -1;
            double ra = NAN, rb = NAN;
            CHECK_OK(rover_sim_step(a, ROVER_ACTION_LEAVE, &ra, &done_a));
            assert_int_equal(departs(b), 1);
            double c[ROVER_MAX_CANDIDATES * ROVER_CANDIDATE_SIZE];
            size_t n = read_candidates(b, c), best = 0;
            for (size_t k = 1; k < n; ++k) {
                if (c[k * ROVER_CANDIDATE_SIZE] > c[best * ROVER_CANDIDATE_SIZE]) best = k;
            }
            for (size_t k = best + 1; k < n; ++k) ties += c[k * ROVER_CANDIDATE_SIZE] == c[best * ROVER_CANDIDATE_SIZE];
            CHECK_OK(rover_sim_leave_to(b, best, &rb, &done_b));
            CHECK_DBL_EQ(ra, rb);
            assert_int_equal(done_a, done_b);
            test_obs oa = test_observe(a), ob = test_observe(b);
            assert_memory_equal(oa.v, ob.v, sizeof oa.v);
            uint64_t sa = 0, sb = 0;
            CHECK_OK(rover_sim_step_count(a, &sa));
            CHECK_OK(rover_sim_step_count(b, &sb));
            assert_true(sa == sb && sa == (uint64_t)leg + 1); /* the drive is one step, the departure none */
        }
        rover_sim_destroy(a);
        rover_sim_destroy(b);
    }
    assert_true(ties > 0); /* the tie rule was exercised */
    rover_model_destroy(m);
}

/* Driving to a chosen candidate: its importance, difficulty and traversal. */
static void leave_to_a_chosen_candidate(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL(VARIED_DRIVES, {"candidate_sites", 8});
    rover_sim *sim = new_sim(m, 3);
    for (size_t pick = 0; pick < 8; ++pick) {
        CHECK_OK(rover_sim_reset(sim, 3, pick));
        assert_int_equal(departs(sim), 1);
        double c[ROVER_MAX_CANDIDATES * ROVER_CANDIDATE_SIZE];
        assert_int_equal(read_candidates(sim, c), 8);
        double r = NAN;
        int done = -1;
        CHECK_OK(rover_sim_leave_to(sim, pick, &r, &done));
        assert_int_equal(done, 0);
        CHECK_DBL_EQ(r, 5.0 * 0.5); /* the start site left: importance 5 x f(0, no) */
        const double *x = c + pick * ROVER_CANDIDATE_SIZE;
        /* 10 - 1 Ah/h x tau, outside the solar window */
        CHECK_OBS(sim, 12.0 - x[ROVER_CANDIDATE_TRAVERSE_TIME], 10.0 - x[ROVER_CANDIDATE_TRAVERSE_TIME], 4.0,
                  x[ROVER_CANDIDATE_DIFFICULTY], x[ROVER_CANDIDATE_IMPORTANCE], 0.0, 0.0);
    }
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* While choosing, the rover can only drive; the state cannot be saved, a clone
   continues identically. */
static void choosing_state(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL(VARIED_DRIVES, {"candidate_sites", 3});
    rover_sim *sim = new_sim(m, 9);
    int choosing = -1;
    CHECK_OK(rover_sim_choosing(sim, &choosing));
    assert_int_equal(choosing, 0);
    EXPECT_ERROR(rover_sim_candidates(sim, NULL, 0, NULL), ROVER_E_STATE, "rover_sim_depart");
    EXPECT_ERROR(rover_sim_leave_to(sim, 0, NULL, NULL), ROVER_E_STATE, "rover_sim_depart");
    assert_int_equal(departs(sim), 1);
    CHECK_OK(rover_sim_choosing(sim, &choosing));
    assert_int_equal(choosing, 1);
    CHECK_OBS(sim, 12.0, 10.0, 4.0, ROVER_DIFFICULTY_EASY, 5.0, 0.0, 0.0); /* nothing moved */
    uint64_t n = 99;
    CHECK_OK(rover_sim_step_count(sim, &n));
    assert_true(n == 0);
    double obs[ROVER_OBS_SIZE];
    rover_sim_state saved;
    EXPECT_ERROR(rover_sim_step(sim, ROVER_ACTION_WAIT, NULL, NULL), ROVER_E_STATE, "rover_sim_leave_to");
    EXPECT_ERROR(rover_sim_step_observe(sim, ROVER_ACTION_LEAVE, NULL, NULL, obs, ROVER_OBS_SIZE), ROVER_E_STATE,
                 "choosing");
    EXPECT_ERROR(rover_sim_decide(sim, ROVER_CHOICE_LEAVE, NULL, NULL), ROVER_E_STATE, "choosing");
    EXPECT_ERROR(rover_sim_investigate(sim, NULL, NULL, NULL), ROVER_E_STATE, "choosing");
    EXPECT_ERROR(rover_sim_depart(sim, NULL, NULL, NULL), ROVER_E_STATE, "already choosing");
    EXPECT_ERROR(rover_sim_save_state(sim, &saved), ROVER_E_STATE, "choosing");
    EXPECT_ERROR(rover_sim_leave_to(sim, 3, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "candidate_sites = 3");
    double c[ROVER_CANDIDATE_SIZE * 3];
    size_t count = 0;
    EXPECT_ERROR(rover_sim_candidates(sim, c, 8, &count), ROVER_E_INVALID_ARGUMENT, "candidate_sites");
    EXPECT_ERROR(rover_sim_candidates(sim, NULL, 9, &count), ROVER_E_INVALID_ARGUMENT, "NULL");
    CHECK_OK(rover_sim_candidates(sim, NULL, 0, &count));
    assert_int_equal(count, 3);

    rover_sim *copy = NULL;
    CHECK_OK(rover_sim_clone(&copy, sim));
    double r1 = NAN, r2 = NAN;
    CHECK_OK(rover_sim_leave_to(sim, 2, &r1, NULL));
    CHECK_OK(rover_sim_leave_to(copy, 2, &r2, NULL));
    CHECK_DBL_EQ(r1, r2);
    test_obs o1 = test_observe(sim), o2 = test_observe(copy);
    assert_memory_equal(o1.v, o2.v, sizeof o1.v);
    CHECK_OK(rover_sim_choosing(sim, &choosing));
    assert_int_equal(choosing, 0);
    CHECK_OK(rover_sim_save_state(sim, &saved)); /* at a site again */
    /* A reset ends the choice too. */
    assert_int_equal(departs(copy), 1);
    CHECK_OK(rover_sim_reset(copy, 9, 0));
    CHECK_OK(rover_sim_choosing(copy, &choosing));
    assert_int_equal(choosing, 0);
    rover_sim_destroy(copy);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* A departure the battery cannot pay for is the wait a leave would be. */
static void depart_without_battery_waits(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL(VARIED_DRIVES, {"candidate_sites", 2}, {"battery_initial", 0.5});
    rover_sim *sim = new_sim(m, 1);
    int departed = -1, done = -1;
    double r = NAN;
    CHECK_OK(rover_sim_depart(sim, &departed, &r, &done));
    assert_int_equal(departed, 0);
    assert_int_equal(done, 0);
    CHECK_DBL_EQ(r, 0.0);
    CHECK_OBS(sim, 11.75, 0.625, 4.0, ROVER_DIFFICULTY_EASY, 5.0, 0.0, 0.0); /* 0.25 h at +0.5 Ah/h */
    int choosing = -1;
    CHECK_OK(rover_sim_choosing(sim, &choosing));
    assert_int_equal(choosing, 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

static void calls_that_need_a_variant(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_sim *sim = new_sim(m, 1);
    double b[ROVER_BELIEF_SIZE];
    uint32_t f = 0;
    EXPECT_ERROR(rover_sim_depart(sim, NULL, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "candidate_sites > 1");
    EXPECT_ERROR(rover_sim_belief(sim, b, ROVER_BELIEF_SIZE), ROVER_E_INVALID_ARGUMENT, "hidden_difficulty = 1");
    EXPECT_ERROR(rover_sim_spectrometer_runs(sim, &f, NULL), ROVER_E_INVALID_ARGUMENT, "hidden_difficulty = 1");
    rover_sim_destroy(sim);
    rover_model_destroy(m);
    m = TEST_MODEL({"hidden_difficulty", 1});
    sim = new_sim(m, 1);
    EXPECT_ERROR(rover_sim_belief(sim, b, 2), ROVER_E_INVALID_ARGUMENT, "ROVER_BELIEF_SIZE");
    EXPECT_ERROR(rover_sim_belief(sim, NULL, 3), ROVER_E_INVALID_ARGUMENT, "out");
    rover_sim_destroy(sim);
    rover_model_destroy(m);
    /* The solver covers every variant (test_solver_variants). */
    m = TEST_MODEL({"candidate_sites", 2}, {"candidate_importance_correlation", 0.5}, {"hidden_difficulty", 1});
    rover_solver_options o;
    CHECK_OK(rover_solver_options_init(&o, ROVER_SOLVER_OPTIONS_VERSION));
    rover_solver *s = NULL;
    CHECK_OK(rover_solver_create(&s, m, &o));
    rover_solver_destroy(s);
    rover_model_destroy(m);
}

/* correlation 1: every candidate has the importance of the site left. */
static void correlation_one_copies_the_importance(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"candidate_sites", 5}, {"candidate_importance_correlation", 1.0});
    rover_sim *sim = new_sim(m, 11);
    for (int leg = 0; leg < 6; ++leg) {
        double here = test_obs_get(sim, ROVER_OBS_IMPORTANCE);
        assert_int_equal(departs(sim), 1);
        double c[ROVER_MAX_CANDIDATES * ROVER_CANDIDATE_SIZE];
        size_t n = read_candidates(sim, c);
        for (size_t k = 0; k < n; ++k) CHECK_DBL_EQ(c[k * ROVER_CANDIDATE_SIZE + ROVER_CANDIDATE_IMPORTANCE], here);
        CHECK_OK(rover_sim_leave_to(sim, (size_t)leg % n, NULL, NULL));
    }
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* correlation rho: a candidate copies the importance with probability rho,
   else draws it uniformly, so it equals the site's with rho + (1 - rho) / 10. */
static void correlation_probability(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"candidate_sites", 4}, {"candidate_importance_correlation", 0.5},
                                {"traverse_time_min", 0.01}, {"traverse_time_max", 0.01}, {"traverse_energy_rate", 0});
    rover_sim *sim = new_sim(m, 5);
    long same = 0, total = 0;
    for (int leg = 0; leg < 1000; ++leg) {
        double here = test_obs_get(sim, ROVER_OBS_IMPORTANCE);
        assert_int_equal(departs(sim), 1);
        double c[ROVER_MAX_CANDIDATES * ROVER_CANDIDATE_SIZE];
        size_t n = read_candidates(sim, c);
        for (size_t k = 0; k < n; ++k) same += c[k * ROVER_CANDIDATE_SIZE] == here;
        total += (long)n;
        CHECK_OK(rover_sim_leave_to(sim, 0, NULL, NULL));
    }
    const double p = 0.5 + 0.5 / 10.0, se = sqrt(p * (1 - p) / (double)total);
    CHECK_NEAR((double)same / (double)total, p, 4 * se);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* With accuracy 1 the indication is the truth (the observed model's value,
   same stream up to the indication draw); with accuracy 0 it never is. */
static void indication_accuracy_extremes(void **state) {
    (void)state;
    rover_model *seen = TEST_MODEL(VARIED_DRIVES);
    rover_model *right = TEST_MODEL(VARIED_DRIVES, {"hidden_difficulty", 1}, {"difficulty_indication_accuracy", 1});
    rover_model *wrong = TEST_MODEL(VARIED_DRIVES, {"hidden_difficulty", 1}, {"difficulty_indication_accuracy", 0});
    int counts[3] = {0, 0, 0};
    for (uint64_t e = 0; e < 300; ++e) {
        rover_sim *a = new_sim(seen, 2), *b = new_sim(right, 2), *c = new_sim(wrong, 2);
        CHECK_OK(rover_sim_reset(a, 2, e));
        CHECK_OK(rover_sim_reset(b, 2, e));
        CHECK_OK(rover_sim_reset(c, 2, e));
        test_step(a, ROVER_ACTION_LEAVE, 0);
        test_step(b, ROVER_ACTION_LEAVE, 0);
        test_step(c, ROVER_ACTION_LEAVE, 0);
        double d = test_obs_get(a, ROVER_OBS_DIFFICULTY);
        CHECK_DBL_EQ(test_obs_get(b, ROVER_OBS_DIFFICULTY), d);
        double w = test_obs_get(c, ROVER_OBS_DIFFICULTY);
        assert_true(w != d && w >= 0 && w <= 2);
        counts[((int)w - (int)d + 3) % 3]++;
        /* Only the difficulty is hidden: the rest is the same state. */
        CHECK_DBL_EQ(test_obs_get(c, ROVER_OBS_TIME), test_obs_get(a, ROVER_OBS_TIME));
        CHECK_DBL_EQ(test_obs_get(c, ROVER_OBS_IMPORTANCE), test_obs_get(a, ROVER_OBS_IMPORTANCE));
        rover_sim_destroy(a);
        rover_sim_destroy(b);
        rover_sim_destroy(c);
    }
    /* Both wrong values occur, about equally (each with probability 1/2). */
    assert_true(counts[1] > 100 && counts[2] > 100);
    rover_model_destroy(seen);
    rover_model_destroy(right);
    rover_model_destroy(wrong);
}

/* The belief to the letter of docs/model.md, from the indication and the counts. */
static void expected_belief(double q, const double s[3], int x, uint32_t nf, uint32_t ns, double out[3]) {
    const double o = (1.0 - q) / 2.0;
    double w[3], t;
    for (int d = 0; d < 3; ++d) w[d] = d == x ? q : o;
    t = (w[0] + w[1]) + w[2];
    for (int d = 0; d < 3; ++d) w[d] /= t;
    for (uint32_t n = 0; n < nf; ++n) {
        for (int d = 0; d < 3; ++d) w[d] *= 1.0 - s[d];
        t = (w[0] + w[1]) + w[2];
        for (int d = 0; d < 3; ++d) w[d] /= t;
    }
    for (uint32_t n = 0; n < ns; ++n) {
        for (int d = 0; d < 3; ++d) w[d] *= s[d];
        t = (w[0] + w[1]) + w[2];
        for (int d = 0; d < 3; ++d) w[d] /= t;
    }
    memcpy(out, w, sizeof w);
}

#define HIDDEN_MODEL                                                                                          \
    TEST_MODEL({"hidden_difficulty", 1}, {"difficulty_indication_accuracy", 0.7},                             \
               {"spectrometer_success_easy", 0.9}, {"spectrometer_success_medium", 0.5},                      \
               {"spectrometer_success_hard", 0.125}, {"spectrometer_time_min", 0.125}, {"spectrometer_time_max", 0.125}, \
               {"spectrometer_energy", 0.0}, {"traverse_energy_rate", 0.0}, {"start_difficulty", 2})

static void belief_rules(void **state) {
    (void)state;
    const double s[3] = {0.9, 0.5, 0.125};
    rover_model *m = HIDDEN_MODEL;
    rover_sim *sim = new_sim(m, 4);
    double b[3], want[3];
    uint32_t nf = 9, ns = 9;
    /* The start site's difficulty is known. */
    CHECK_OK(rover_sim_belief(sim, b, 3));
    CHECK_DBL_EQ(b[0], 0.0);
    CHECK_DBL_EQ(b[1], 0.0);
    CHECK_DBL_EQ(b[2], 1.0);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_DIFFICULTY), 2.0);
    test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
    CHECK_OK(rover_sim_belief(sim, b, 3));
    CHECK_DBL_EQ(b[2], 1.0);
    int exercised_failure = 0, exercised_success = 0;
    for (int leg = 0; leg < 6; ++leg) {
        test_step(sim, ROVER_ACTION_LEAVE, 0);
        const int x = (int)test_obs_get(sim, ROVER_OBS_DIFFICULTY);
        CHECK_OK(rover_sim_spectrometer_runs(sim, &nf, &ns));
        assert_true(nf == 0 && ns == 0);
        CHECK_OK(rover_sim_belief(sim, b, 3));
        expected_belief(0.7, s, x, 0, 0, want);
        assert_memory_equal(b, want, sizeof b);
        assert_true(b[x] > b[(x + 1) % 3]); /* the indication points at its value */
        /* Five runs, counted by outcome; the belief follows the counts. */
        uint32_t f = 0, g = 0;
        for (int run = 0; run < 5; ++run) {
            double before = test_obs_get(sim, ROVER_OBS_SPECTROMETER);
            test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
            CHECK_OK(rover_sim_spectrometer_runs(sim, &nf, &ns));
            if (nf == f + 1 && ns == g) {
                ++f;
                CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_SPECTROMETER), before);
                exercised_failure = 1;
            } else {
                assert_true(ns == g + 1 && nf == f);
                ++g;
                CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_SPECTROMETER), 1.0);
                exercised_success = 1;
            }
            CHECK_OK(rover_sim_belief(sim, b, 3));
            expected_belief(0.7, s, x, f, g, want);
            assert_memory_equal(b, want, sizeof b);
            CHECK_NEAR(b[0] + b[1] + b[2], 1.0, 1e-15);
        }
    }
    assert_true(exercised_failure && exercised_success);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* The belief is the posterior: averaged over arrivals, its prediction of the
   first run's success matches the frequency of success (so the indication's
   likelihood is the one the belief assumes), and so does its prediction after
   a failed run. */
static void belief_is_calibrated(void **state) {
    (void)state;
    const double s[3] = {0.9, 0.5, 0.125};
    rover_model *m = HIDDEN_MODEL;
    rover_sim *sim = new_sim(m, 6);
    double predicted[2] = {0, 0}, variance[2] = {0, 0};
    long successes[2] = {0, 0}, trials[2] = {0, 0};
    for (uint64_t e = 0; e < 2000; ++e) {
        CHECK_OK(rover_sim_reset(sim, 6, e));
        for (int leg = 0; leg < 6; ++leg) {
            test_step(sim, ROVER_ACTION_LEAVE, 0);
            for (int k = 0; k < 2; ++k) {
                double b[3];
                CHECK_OK(rover_sim_belief(sim, b, 3));
                const double p = b[0] * s[0] + b[1] * s[1] + b[2] * s[2];
                test_step(sim, ROVER_ACTION_SPECTROMETER, 0);
                const int ok = test_obs_get(sim, ROVER_OBS_SPECTROMETER) == 1.0;
                predicted[k] += p;
                variance[k] += p * (1 - p);
                successes[k] += ok;
                trials[k] += 1;
                if (ok) break; /* the second prediction is after a failure */
            }
        }
    }
    for (int k = 0; k < 2; ++k) {
        assert_true(trials[k] > 1000);
        CHECK_NEAR((double)successes[k], predicted[k], 4 * sqrt(variance[k]));
    }
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* A saved state of a hidden-difficulty model keeps the truth and the counts. */
static void hidden_state_save_restore(void **state) {
    (void)state;
    rover_model *m = HIDDEN_MODEL;
    rover_sim *a = new_sim(m, 8), *b = new_sim(m, 99);
    test_step(a, ROVER_ACTION_LEAVE, 0);
    test_step(a, ROVER_ACTION_SPECTROMETER, 0);
    test_step(a, ROVER_ACTION_SPECTROMETER, 0);
    rover_sim_state saved;
    CHECK_OK(rover_sim_save_state(a, &saved));
    CHECK_OK(rover_sim_restore_state(b, &saved));
    double ba[3], bb[3];
    CHECK_OK(rover_sim_belief(a, ba, 3));
    CHECK_OK(rover_sim_belief(b, bb, 3));
    assert_memory_equal(ba, bb, sizeof ba);
    for (int i = 0; i < 40 && !test_is_done(a); ++i) {
        int act = i % 3 == 2 ? ROVER_ACTION_LEAVE : ROVER_ACTION_SPECTROMETER;
        double ra = test_step(a, act, -1), rb = test_step(b, act, -1);
        CHECK_DBL_EQ(ra, rb);
        CHECK_OK(rover_sim_belief(a, ba, 3));
        CHECK_OK(rover_sim_belief(b, bb, 3));
        assert_memory_equal(ba, bb, sizeof ba);
    }
    rover_sim_destroy(a);
    rover_sim_destroy(b);
    rover_model_destroy(m);
}

/* A solver policy decides for the model variant it was solved for: evaluation
   and rover_policy_act refuse a base-model solver policy on a variant. */
static void solver_policy_refuses_the_variants(void **state) {
    (void)state;
    rover_model *base = NULL;
    CHECK_OK(rover_model_create(&base));
    rover_solver_options o;
    CHECK_OK(rover_solver_options_init(&o, ROVER_SOLVER_OPTIONS_VERSION));
    o.actions = ROVER_SOLVER_MACRO;
    o.time_step = 0.1;
    o.battery_step = 0.4;
    rover_solver *s = NULL;
    CHECK_OK(rover_solver_create(&s, base, &o));
    CHECK_OK(rover_solver_run(s, NULL, NULL));
    rover_policy *p = NULL;
    CHECK_OK(rover_solver_policy(s, &p));
    rover_summary sum;
    CHECK_OK(rover_evaluate(base, p, 100, 1, 1, &sum, NULL, 0));
    static const char *const variant[] = {"candidate_sites", "candidate_importance_correlation", "hidden_difficulty"};
    static const double value[] = {2, 0.5, 1};
    for (int i = 0; i < 3; ++i) {
        rover_model *m = NULL;
        CHECK_OK(rover_model_create(&m));
        CHECK_OK(rover_model_set(m, variant[i], value[i]));
        EXPECT_ERROR(rover_evaluate(m, p, 100, 1, 1, &sum, NULL, 0), ROVER_E_MISMATCH, "solved for");
        rover_sim *sim = new_sim(m, 1);
        int a = -1;
        EXPECT_ERROR(rover_policy_act(p, sim, &a), ROVER_E_MISMATCH, "solved for");
        rover_sim_destroy(sim);
        rover_model_destroy(m);
    }
    rover_policy_destroy(p);
    rover_solver_destroy(s);
    rover_model_destroy(base);
}

/* Threshold policies and evaluation run on the variants (through the default
   candidate); with more candidates the threshold policy earns more. */
static void threshold_policy_on_the_variants(void **state) {
    (void)state;
    rover_model *m1 = NULL, *m4 = NULL, *mh = NULL;
    CHECK_OK(rover_model_create(&m1));
    CHECK_OK(rover_model_create(&m4));
    CHECK_OK(rover_model_set(m4, "candidate_sites", 4));
    CHECK_OK(rover_model_create(&mh));
    CHECK_OK(rover_model_set(mh, "hidden_difficulty", 1));
    rover_policy *p = NULL;
    CHECK_OK(rover_policy_create_threshold(&p, 5));
    rover_summary s1, s4, sh;
    CHECK_OK(rover_evaluate(m1, p, 2000, 3, 1, &s1, NULL, 0));
    CHECK_OK(rover_evaluate(m4, p, 2000, 3, 1, &s4, NULL, 0));
    CHECK_OK(rover_evaluate(mh, p, 2000, 3, 1, &sh, NULL, 0));
    assert_true(s4.mean > s1.mean + 4 * hypot(s1.se, s4.se));
    /* The threshold policy ignores the difficulty: hiding it changes nothing
       but the stream, so the means agree statistically. */
    CHECK_NEAR(sh.mean, s1.mean, 4 * hypot(s1.se, sh.se));
    rover_policy_destroy(p);
    rover_model_destroy(m1);
    rover_model_destroy(m4);
    rover_model_destroy(mh);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(parameters_and_ranges),
        cmocka_unit_test(fingerprint_unchanged_at_defaults),
        cmocka_unit_test(dump_names_variants_only_when_set),
        cmocka_unit_test(candidate_zero_is_the_base_next_site),
        cmocka_unit_test(leave_drives_to_the_default_candidate),
        cmocka_unit_test(leave_to_a_chosen_candidate),
        cmocka_unit_test(choosing_state),
        cmocka_unit_test(depart_without_battery_waits),
        cmocka_unit_test(calls_that_need_a_variant),
        cmocka_unit_test(correlation_one_copies_the_importance),
        cmocka_unit_test(correlation_probability),
        cmocka_unit_test(indication_accuracy_extremes),
        cmocka_unit_test(belief_rules),
        cmocka_unit_test(belief_is_calibrated),
        cmocka_unit_test(hidden_state_save_restore),
        cmocka_unit_test(threshold_policy_on_the_variants),
        cmocka_unit_test(solver_policy_refuses_the_variants),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
