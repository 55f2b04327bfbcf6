/*
 * The solver (experimental tier, rover-mdp/solver.h): options, refusals,
 * the bracket's properties (the upper bound is above every policy we can
 * simulate, and falls as the grid is refined), thread-count independence,
 * the policy handle and its file, cancellation.
 */
#include "test_common.h"

#define ROVER_MDP_EXPERIMENTAL
#include <rover-mdp/experimental.h>

static rover_solver *solve_with(const rover_model *m, int actions, double h, double a, uint32_t threads) {
    rover_solver_options o;
    CHECK_OK(rover_solver_options_init(&o, ROVER_SOLVER_OPTIONS_VERSION));
    o.actions = actions;
    o.time_step = h;
    o.battery_step = a;
    o.threads = threads;
    rover_solver *s = NULL;
    CHECK_OK(rover_solver_create(&s, m, &o));
    CHECK_OK(rover_solver_run(s, NULL, NULL));
    return s;
}

static double upper_of(const rover_solver *s) {
    double u = NAN;
    CHECK_OK(rover_solver_upper(s, &u));
    return u;
}

static void test_options(void **state) {
    (void)state;
    rover_solver_options a = ROVER_SOLVER_OPTIONS_INIT, b;
    memset(&b, 0xff, sizeof b);
    CHECK_OK(rover_solver_options_init(&b, ROVER_SOLVER_OPTIONS_VERSION));
    assert_int_equal(a.version, b.version);
    assert_int_equal(a.actions, b.actions);
    assert_true(a.time_step == b.time_step && a.battery_step == b.battery_step);
    assert_int_equal(a.threads, b.threads);
    assert_true(a.memory_limit == b.memory_limit);
    EXPECT_ERROR(rover_solver_options_init(&b, 99), ROVER_E_INVALID_ARGUMENT, "version");
    EXPECT_ERROR(rover_solver_options_init(NULL, ROVER_SOLVER_OPTIONS_VERSION), ROVER_E_INVALID_ARGUMENT, "opts");
}

static void test_refusals(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_solver *s = NULL;
    rover_solver_options o = ROVER_SOLVER_OPTIONS_INIT;
    const double bad[] = {0.0, -0.5, NAN, INFINITY};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        o = (rover_solver_options)ROVER_SOLVER_OPTIONS_INIT;
        o.time_step = bad[i];
        EXPECT_ERROR(rover_solver_create(&s, m, &o), ROVER_E_INVALID_ARGUMENT, "time_step");
        o = (rover_solver_options)ROVER_SOLVER_OPTIONS_INIT;
        o.battery_step = bad[i];
        EXPECT_ERROR(rover_solver_create(&s, m, &o), ROVER_E_INVALID_ARGUMENT, "battery_step");
    }
    assert_null(s);
    /* An action could end in the cell it started from (pictures take 0.153 h). */
    o = (rover_solver_options)ROVER_SOLVER_OPTIONS_INIT;
    o.time_step = 0.125;
    EXPECT_ERROR(rover_solver_create(&s, m, &o), ROVER_E_INVALID_ARGUMENT, "shortest action duration");
    o.time_step = 0.107; /* the spectrometer's shortest run: allowed */
    CHECK_OK(rover_solver_create(&s, m, &o));
    rover_solver_destroy(s);
    s = NULL;
    o = (rover_solver_options)ROVER_SOLVER_OPTIONS_INIT;
    o.actions = 7;
    EXPECT_ERROR(rover_solver_create(&s, m, &o), ROVER_E_INVALID_ARGUMENT, "actions");
    o = (rover_solver_options)ROVER_SOLVER_OPTIONS_INIT;
    o.version = 3;
    EXPECT_ERROR(rover_solver_create(&s, m, &o), ROVER_E_INVALID_ARGUMENT, "version");
    /* Too fine for the memory: refused at once with the estimate (a grid of
       1e-4 h x 1e-4 Ah would need terabytes; nothing is allocated). */
    o = (rover_solver_options)ROVER_SOLVER_OPTIONS_INIT;
    o.time_step = 1e-3;
    o.battery_step = 1e-3;
    uint64_t est = 0;
    CHECK_OK(rover_solver_memory_estimate(m, &o, &est));
    assert_true(est > o.memory_limit);
    EXPECT_ERROR(rover_solver_create(&s, m, &o), ROVER_E_LIMIT, "MB");
    EXPECT_MESSAGE_HAS("take coarser steps");
    assert_null(s);
    /* A solver that has not run has no bound, policy or table. */
    o = (rover_solver_options)ROVER_SOLVER_OPTIONS_INIT;
    CHECK_OK(rover_solver_create(&s, m, &o));
    double u = 0;
    rover_policy *p = NULL;
    EXPECT_ERROR(rover_solver_upper(s, &u), ROVER_E_STATE, "not run");
    EXPECT_ERROR(rover_solver_policy(s, &p), ROVER_E_STATE, "not run");
    /* The default grid is far too large to export; nothing is written. */
    char dir[512], path[600];
    test_mkdtemp(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/mdp.txt", dir);
    EXPECT_ERROR(rover_solver_export(s, path), ROVER_E_LIMIT, "coarser");
    assert_int_equal(test_dir_entries(dir), 0);
    EXPECT_ERROR(rover_solver_export(s, NULL), ROVER_E_INVALID_ARGUMENT, "path");
    test_rmdir(dir);
    rover_solver_destroy(s);
    rover_solver_destroy(NULL);
    rover_model_destroy(m);
}

/* The upper bound is above the mean of every threshold policy (within three
   standard errors) and above the solver's own lower bound, for both sets. */
static void test_upper_above_policies(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    for (int actions = 0; actions <= 1; ++actions) {
        rover_solver *s = solve_with(m, actions, 0.1, 0.25, 0);
        const double u = upper_of(s);
        for (int k = 0; k <= 10; ++k) {
            rover_policy *p = NULL;
            CHECK_OK(rover_policy_create_threshold(&p, k));
            rover_summary r;
            CHECK_OK(rover_evaluate(m, p, 5000, 11 + (uint64_t)k, 0, &r, NULL, 0));
            if (r.mean - 3 * r.se > u) {
                print_error("threshold %d: mean %.4f (se %.4f) above the upper bound %.4f\n", k, r.mean, r.se, u);
                fail();
            }
            rover_policy_destroy(p);
        }
        rover_summary lo;
        CHECK_OK(rover_solver_lower(s, 5000, 3, 0, &lo));
        assert_true(lo.mean - 3 * lo.se <= u);
        double u2 = 0;
        rover_summary lo2;
        CHECK_OK(rover_solver_bracket(s, &u2, &lo2));
        assert_true(u2 == u && lo2.mean == lo.mean && lo2.episodes == 5000);
        rover_solver_destroy(s);
    }
    rover_model_destroy(m);
}

/* Refining the grid (each cell split in two) never raises the bound. */
static void test_refinement(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    const double steps[][2] = {{0.1, 0.4}, {0.05, 0.2}, {0.025, 0.1}};
    for (int actions = 0; actions <= 1; ++actions) {
        double prev = INFINITY;
        for (int g = 0; g < 3; ++g) {
            if (actions == 1 && g == 2) break; /* the finest primitive grid is left to the benchmarks */
            rover_solver *s = solve_with(m, actions, steps[g][0], steps[g][1], 0);
            const double u = upper_of(s);
            if (!(u <= prev)) {
                print_error("actions %d: the bound rose from %.6f to %.6f at steps %g x %g\n", actions, prev, u,
                            steps[g][0], steps[g][1]);
                fail();
            }
            prev = u;
            rover_solver_destroy(s);
        }
    }
    rover_model_destroy(m);
}

/* One or two threads: the same bound, value table and policy table, bit for
   bit, on the default model and on the explicit one. */
static void test_threads_identical(void **state) {
    (void)state;
    rover_model *dm = NULL;
    CHECK_OK(rover_model_create(&dm));
    rover_model *em = test_model();
    const rover_model *models[] = {dm, em};
    const double steps[][2] = {{0.1, 0.25}, {0.25, 0.25}};
    for (int mi = 0; mi < 2; ++mi) {
        for (int actions = 0; actions <= 1; ++actions) {
            rover_solver *a = solve_with(models[mi], actions, steps[mi][0], steps[mi][1], 1);
            rover_solver *b = solve_with(models[mi], actions, steps[mi][0], steps[mi][1], 2);
            assert_memory_equal(&(double){upper_of(a)}, &(double){upper_of(b)}, sizeof(double));
            uint32_t da[4], db[4];
            CHECK_OK(rover_solver_grid(a, da));
            CHECK_OK(rover_solver_grid(b, db));
            assert_memory_equal(da, db, sizeof da);
            const size_t cells = (size_t)da[0] * da[1] * da[2];
            double *va = malloc(cells * sizeof(double)), *vb = malloc(cells * sizeof(double));
            uint8_t *pa = malloc(cells * da[3]), *pb = malloc(cells * da[3]);
            assert_non_null(va);
            assert_non_null(vb);
            assert_non_null(pa);
            assert_non_null(pb);
            CHECK_OK(rover_solver_value(a, va, cells));
            CHECK_OK(rover_solver_value(b, vb, cells));
            assert_memory_equal(va, vb, cells * sizeof(double));
            CHECK_OK(rover_solver_policy_table(a, pa, cells * da[3]));
            CHECK_OK(rover_solver_policy_table(b, pb, cells * da[3]));
            assert_memory_equal(pa, pb, cells * da[3]);
            EXPECT_ERROR(rover_solver_value(a, va, cells - 1), ROVER_E_INVALID_ARGUMENT, "len");
            /* Every arrival value is an upper bound, so never negative. */
            for (size_t c = 0; c < cells; ++c) assert_true(va[c] >= 0.0);
            free(va);
            free(vb);
            free(pa);
            free(pb);
            rover_solver_destroy(a);
            rover_solver_destroy(b);
        }
    }
    rover_model_destroy(dm);
    rover_model_destroy(em);
}

/* The explicit model (durations and energies on the grid's lattice): the
   bound stays above its policies. */
static void test_explicit_model(void **state) {
    (void)state;
    rover_model *m = test_model();
    for (int actions = 0; actions <= 1; ++actions) {
        rover_solver *s = solve_with(m, actions, 0.25, 0.25, 0);
        const double u = upper_of(s);
        rover_summary lo;
        CHECK_OK(rover_solver_lower(s, 2000, 1, 0, &lo));
        assert_true(lo.mean - 3 * lo.se <= u);
        for (int k = 0; k <= 10; ++k) {
            rover_policy *p = NULL;
            rover_summary r;
            CHECK_OK(rover_policy_create_threshold(&p, k));
            CHECK_OK(rover_evaluate(m, p, 2000, 1, 0, &r, NULL, 0));
            assert_true(r.mean - 3 * r.se <= u);
            rover_policy_destroy(p);
        }
        rover_solver_destroy(s);
    }
    rover_model_destroy(m);
}

static int cancel_after(double fraction, void *user) {
    int *calls = user;
    ++*calls;
    assert_true(fraction > 0.0 && fraction <= 1.0);
    return *calls >= 3;
}

static void test_cancel(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_solver_options o = ROVER_SOLVER_OPTIONS_INIT;
    o.time_step = 0.1;
    o.battery_step = 0.5;
    rover_solver *s = NULL;
    CHECK_OK(rover_solver_create(&s, m, &o));
    int calls = 0;
    EXPECT_ERROR(rover_solver_run(s, cancel_after, &calls), ROVER_E_CANCELLED, "cancel");
    assert_int_equal(calls, 3);
    double u;
    EXPECT_STATUS(rover_solver_upper(s, &u), ROVER_E_STATE);
    rover_solver_destroy(s);
    rover_model_destroy(m);
}

/* The greedy policy: kind, action set, choose/act, file round trip. */
static void test_policy_and_file(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    char dir[512], path[600];
    test_mkdtemp(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/solver.pol", dir);
    for (int actions = 0; actions <= 1; ++actions) {
        rover_solver *s = solve_with(m, actions, 0.1, 0.25, 0);
        rover_policy *p = NULL;
        CHECK_OK(rover_solver_policy(s, &p));
        int kind = -1, set = -1;
        CHECK_OK(rover_policy_kind_get(p, &kind));
        assert_int_equal(kind, ROVER_POLICY_SOLVER);
        CHECK_OK(rover_policy_action_set(p, &set));
        assert_int_equal(set, actions);
        rover_sim *sim = NULL;
        CHECK_OK(rover_sim_create(&sim, m, 5));
        int c = -1, act = -1;
        if (actions == ROVER_SOLVER_MACRO) CHECK_OK(rover_policy_choose(p, sim, &c));
        else EXPECT_ERROR(rover_policy_choose(p, sim, &c), ROVER_E_INVALID_ARGUMENT, "primitive");
        CHECK_OK(rover_policy_act(p, sim, &act));
        assert_true(act >= ROVER_ACTION_LEAVE && act <= ROVER_ACTION_WAIT);
        rover_summary r1, r2;
        CHECK_OK(rover_evaluate(m, p, 2000, 9, 0, &r1, NULL, 0));
        CHECK_OK(rover_policy_save(p, m, path));
        rover_policy *q = NULL;
        CHECK_OK(rover_policy_load(&q, m, path, 0));
        CHECK_OK(rover_evaluate(m, q, 2000, 9, 0, &r2, NULL, 0));
        assert_true(r1.mean == r2.mean && r1.sd == r2.sd);
        double steps[2], up = 0;
        uint32_t dims[4];
        CHECK_OK(rover_policy_solver_grid(q, steps, dims, &up));
        assert_true(steps[0] == 0.1 && steps[1] == 0.25 && up == upper_of(s));
        assert_int_equal(dims[3], actions ? 180 : 30);
        rover_policy_destroy(q);
        /* A damaged payload is refused by its checksum. */
        size_t len = 0;
        char *bytes = test_read_file(path, &len);
        bytes[len - 3] ^= 0x55;
        test_write_file(path, bytes, len);
        free(bytes);
        EXPECT_ERROR(rover_policy_load(&q, m, path, 0), ROVER_E_PARSE, "checksum");
        /* Another model: refused unless allowed. */
        CHECK_OK(rover_policy_save(p, m, path));
        rover_model *m2 = NULL;
        CHECK_OK(rover_model_clone(&m2, m));
        CHECK_OK(rover_model_set(m2, "picture_energy", 0.05));
        EXPECT_ERROR(rover_policy_load(&q, m2, path, 0), ROVER_E_MISMATCH, "fingerprint");
        CHECK_OK(rover_policy_load(&q, m2, path, ROVER_LOAD_ALLOW_MODEL_MISMATCH));
        rover_policy_destroy(q);
        rover_model_destroy(m2);
        rover_sim_destroy(sim);
        rover_policy_destroy(p);
        rover_solver_destroy(s);
    }
    /* Every two-action policy is in the macro set; act gives its first step. */
    rover_policy *t = NULL;
    int set = -1, act = -1;
    CHECK_OK(rover_policy_create_threshold(&t, 0));
    CHECK_OK(rover_policy_action_set(t, &set));
    assert_int_equal(set, ROVER_SOLVER_MACRO);
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 5));
    CHECK_OK(rover_policy_act(t, sim, &act));
    assert_int_equal(act, ROVER_ACTION_PICTURE);
    double steps[2];
    uint32_t dims[4];
    EXPECT_ERROR(rover_policy_solver_grid(t, steps, dims, NULL), ROVER_E_INVALID_ARGUMENT, "not a solver policy");
    rover_sim_destroy(sim);
    rover_policy_destroy(t);
    test_rmdir(dir);
    rover_model_destroy(m);
}

/* The presets: the default one is the init's grid for both action sets, the
   fine one finer per action set and within the default memory limit; a
   step set afterwards overrides the preset's; bad input changes nothing. */
static void test_presets(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    const rover_solver_options init = ROVER_SOLVER_OPTIONS_INIT;
    for (int actions = 0; actions <= 1; ++actions) {
        rover_solver_options o = ROVER_SOLVER_OPTIONS_INIT;
        o.actions = actions;
        o.time_step = 0.5;
        CHECK_OK(rover_solver_options_preset(&o, ROVER_SOLVER_PRECISION_DEFAULT));
        assert_true(o.time_step == init.time_step && o.battery_step == init.battery_step);
        assert_int_equal(o.actions, actions);
        CHECK_OK(rover_solver_options_preset(&o, ROVER_SOLVER_PRECISION_FINE));
        const double fine_h = actions == ROVER_SOLVER_MACRO ? 1.0 / 512.0 : 1.0 / 256.0;
        assert_true(o.time_step == fine_h && o.battery_step == 0.025);
        uint64_t est = 0;
        CHECK_OK(rover_solver_memory_estimate(m, &o, &est));
        assert_true(est <= o.memory_limit && est < 1400000000ull);
        rover_solver_options before = o;
        EXPECT_ERROR(rover_solver_options_preset(&o, 2), ROVER_E_INVALID_ARGUMENT, "precision");
        assert_memory_equal(&o, &before, sizeof o);
        o.actions = 5;
        EXPECT_ERROR(rover_solver_options_preset(&o, ROVER_SOLVER_PRECISION_FINE), ROVER_E_INVALID_ARGUMENT, "actions");
        o.actions = actions;
        o.version = 9;
        EXPECT_ERROR(rover_solver_options_preset(&o, ROVER_SOLVER_PRECISION_FINE), ROVER_E_INVALID_ARGUMENT, "version");
    }
    EXPECT_ERROR(rover_solver_options_preset(NULL, 0), ROVER_E_INVALID_ARGUMENT, "opts");
    /* The fine grid's policy file cannot fit: refused before any solve. */
    rover_solver_options o = ROVER_SOLVER_OPTIONS_INIT;
    o.actions = ROVER_SOLVER_MACRO;
    rover_solver *s = NULL;
    CHECK_OK(rover_solver_create(&s, m, &o));
    CHECK_OK(rover_solver_check_save(s));
    rover_solver_destroy(s);
    CHECK_OK(rover_solver_options_preset(&o, ROVER_SOLVER_PRECISION_FINE));
    s = NULL;
    CHECK_OK(rover_solver_create(&s, m, &o));
    EXPECT_ERROR(rover_solver_check_save(s), ROVER_E_LIMIT, "98 MB");
    rover_solver_destroy(s);
    EXPECT_ERROR(rover_solver_check_save(NULL), ROVER_E_INVALID_ARGUMENT, "solver");
    rover_model_destroy(m);
}

/* Legal durations that are not a whole number of time steps in floating
   point (0.3 h is 2.9999999999999996 steps of 0.1 h) once made the ring of
   kept slices one slice short: every grid x duration combination solves,
   and its bound stays above a threshold policy. */
static void test_grid_durations(void **state) {
    (void)state;
    const double steps[] = {0.1, 0.05, 0.03, 1.0 / 32.0, 0.07};
    const double durations[] = {0.25, 0.3, 0.6, 0.7, 1.2};
    const char *params[] = {"wait_time", "picture_time_max", "traverse_time_max"};
    for (size_t pi = 0; pi < 3; ++pi) {
        for (size_t di = 0; di < sizeof durations / sizeof durations[0]; ++di) {
            /* A drive longer than 0.6 h would use more than the battery holds. */
            if (pi == 2 && durations[di] > 0.6) continue;
            rover_model *m = NULL;
            CHECK_OK(rover_model_create(&m));
            CHECK_OK(rover_model_set(m, params[pi], durations[di]));
            rover_policy *t = NULL;
            rover_summary r;
            CHECK_OK(rover_policy_create_threshold(&t, 4));
            CHECK_OK(rover_evaluate(m, t, 1000, 5, 0, &r, NULL, 0));
            for (size_t hi = 0; hi < sizeof steps / sizeof steps[0]; ++hi) {
                const int actions = (hi + di) % 2 ? ROVER_SOLVER_PRIMITIVE : ROVER_SOLVER_MACRO;
                rover_solver_options o = ROVER_SOLVER_OPTIONS_INIT;
                o.actions = actions;
                o.time_step = steps[hi];
                o.battery_step = 0.5;
                rover_solver *s = NULL;
                CHECK_OK(rover_solver_create(&s, m, &o));
                if (rover_solver_run(s, NULL, NULL) != ROVER_OK) {
                    print_error("%s = %g, time step %g: %s\n", params[pi], durations[di], steps[hi], rover_last_error());
                    fail();
                }
                const double u = upper_of(s);
                if (!(r.mean - 3 * r.se <= u)) {
                    print_error("%s = %g, time step %g: threshold 4 at %.4f (se %.4f) above the bound %.4f\n",
                                params[pi], durations[di], steps[hi], r.mean, r.se, u);
                    fail();
                }
                rover_solver_destroy(s);
            }
            rover_policy_destroy(t);
            rover_model_destroy(m);
        }
    }
}

/* The lookahead policy: the lower bound simulates it, it is a policy handle
   of its own (not savable), its steps are checked, and on a variant it does
   not cover the lower bound falls back to the stored choice. */
static void test_lookahead(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    for (int actions = 0; actions <= 1; ++actions) {
        rover_solver_options o = ROVER_SOLVER_OPTIONS_INIT;
        o.actions = actions;
        o.time_step = 0.1;
        o.battery_step = 0.5;
        rover_solver *s = NULL;
        CHECK_OK(rover_solver_create(&s, m, &o));
        rover_policy *p = NULL;
        EXPECT_ERROR(rover_solver_lookahead_policy(s, &p), ROVER_E_STATE, "not run");
        EXPECT_ERROR(rover_solver_lookahead_stats(s, NULL, NULL, NULL), ROVER_E_STATE, "has not run");
        EXPECT_ERROR(rover_solver_set_lookahead(s, -1.0, 0.0), ROVER_E_INVALID_ARGUMENT, "positive");
        EXPECT_ERROR(rover_solver_set_lookahead(s, 0.2, 0.0), ROVER_E_INVALID_ARGUMENT, "shortest");
        EXPECT_ERROR(rover_solver_set_lookahead(s, 0.0005, 0.0005), ROVER_E_LIMIT, "MB");
        CHECK_OK(rover_solver_set_lookahead(s, 0.1, 0.5));
        CHECK_OK(rover_solver_run(s, NULL, NULL));
        rover_summary lo, r, stored;
        CHECK_OK(rover_solver_lower(s, 3000, 5, 0, &lo));
        double sec = -1, steps[2] = {0, 0};
        uint64_t bytes = 0;
        CHECK_OK(rover_solver_lookahead_stats(s, &sec, &bytes, steps));
        assert_true(sec >= 0 && bytes > 0 && steps[0] == 0.1 && steps[1] == 0.5);
        CHECK_OK(rover_solver_lookahead_policy(s, &p));
        CHECK_OK(rover_evaluate(m, p, 3000, 5, 0, &r, NULL, 0));
        assert_true(r.mean == lo.mean && r.sd == lo.sd);
        int kind = -1;
        CHECK_OK(rover_policy_kind_get(p, &kind));
        assert_int_equal(kind, ROVER_POLICY_SOLVER);
        char dir[256], path[512];
        test_mkdtemp(dir, sizeof dir);
        snprintf(path, sizeof path, "%s/lookahead.pol", dir);
        EXPECT_ERROR(rover_policy_save(p, m, path), ROVER_E_INVALID_ARGUMENT, "cannot be saved");
        test_rmdir(dir);
        rover_policy *q = NULL;
        CHECK_OK(rover_solver_policy(s, &q));
        CHECK_OK(rover_evaluate(m, q, 3000, 5, 0, &stored, NULL, 0));
        assert_true(stored.mean != lo.mean);
        /* another model: refused */
        rover_model *other = NULL;
        CHECK_OK(rover_model_create(&other));
        CHECK_OK(rover_model_set(other, "picture_energy", 0.05));
        EXPECT_ERROR(rover_evaluate(other, p, 10, 1, 0, &r, NULL, 0), ROVER_E_MISMATCH, "fingerprint");
        rover_model_destroy(other);
        rover_policy_destroy(q);
        rover_policy_destroy(p);
        rover_solver_destroy(s);
    }
    /* a variant the lookahead does not cover: the stored choice's lower bound */
    CHECK_OK(rover_model_set(m, "candidate_sites", 2));
    rover_solver *s = solve_with(m, 0, 0.1, 0.5, 0);
    rover_policy *p = NULL;
    EXPECT_ERROR(rover_solver_lookahead_policy(s, &p), ROVER_E_INVALID_ARGUMENT, "candidate_sites");
    rover_summary lo, r;
    CHECK_OK(rover_solver_lower(s, 500, 5, 0, &lo));
    EXPECT_ERROR(rover_solver_lookahead_stats(s, NULL, NULL, NULL), ROVER_E_STATE, "has not run");
    CHECK_OK(rover_solver_policy(s, &p));
    CHECK_OK(rover_evaluate(m, p, 500, 5, 0, &r, NULL, 0));
    assert_true(r.mean == lo.mean);
    rover_policy_destroy(p);
    rover_solver_destroy(s);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_options),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_upper_above_policies),
        cmocka_unit_test(test_refinement),
        cmocka_unit_test(test_threads_identical),
        cmocka_unit_test(test_explicit_model),
        cmocka_unit_test(test_cancel),
        cmocka_unit_test(test_policy_and_file),
        cmocka_unit_test(test_grid_durations),
        cmocka_unit_test(test_presets),
        cmocka_unit_test(test_lookahead),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
