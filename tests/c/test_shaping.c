/*
 * Shaping (rover-mdp/learners.h, experimental): the warm start from a policy
 * and potential-based shaping with a solver's value. The warm start's Q is
 * recomputed here from simulated days (the first-visit mean returns of the
 * policy); the shaped updates are checked by hand on a deterministic day,
 * with the potential read from the solver's value table by the cell rule of
 * solver.h; a shaped run continued after a save and load matches one run
 * uninterrupted.
 */
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/experimental.h"
#include "test_common.h"
#include "test_learner_helpers.h"


static rover_policy *solve(const rover_model *m, int actions, double time_step, double battery_step) {
    rover_solver_options o;
    CHECK_OK(rover_solver_options_init(&o, ROVER_SOLVER_OPTIONS_VERSION));
    o.actions = actions;
    o.time_step = time_step;
    o.battery_step = battery_step;
    o.threads = 1;
    rover_solver *s = NULL;
    CHECK_OK(rover_solver_create(&s, m, &o));
    CHECK_OK(rover_solver_run(s, NULL, NULL));
    rover_policy *p = NULL;
    CHECK_OK(rover_solver_policy(s, &p));
    rover_solver_destroy(s);
    return p;
}

/* The solver's value table and grid, to compute Phi independently of the library's learner. */
typedef struct potential {
    double *value;
    double steps[2];
    uint32_t dims[4];
} potential;

static potential potential_of(const rover_model *m, int actions, double time_step, double battery_step) {
    rover_solver_options o;
    CHECK_OK(rover_solver_options_init(&o, ROVER_SOLVER_OPTIONS_VERSION));
    o.actions = actions;
    o.time_step = time_step;
    o.battery_step = battery_step;
    o.threads = 1;
    rover_solver *s = NULL;
    CHECK_OK(rover_solver_create(&s, m, &o));
    CHECK_OK(rover_solver_run(s, NULL, NULL));
    potential p;
    p.steps[0] = time_step;
    p.steps[1] = battery_step;
    CHECK_OK(rover_solver_grid(s, p.dims));
    size_t cells = (size_t)p.dims[0] * p.dims[1] * p.dims[2];
    p.value = malloc(cells * sizeof *p.value);
    assert_non_null(p.value);
    CHECK_OK(rover_solver_value(s, p.value, cells));
    rover_solver_destroy(s);
    return p;
}

/* solver.h: time cell k covers (k h, (k+1) h], battery cell j [j a, (j+1) a), both clamped; storage clamped. */
static double phi(const potential *p, const rover_sim *sim) {
    if (test_is_done(sim)) return 0.0;
    double t = test_obs_get(sim, ROVER_OBS_TIME), b = test_obs_get(sim, ROVER_OBS_BATTERY);
    long k = (long)ceil(t / p->steps[0]) - 1, j = (long)floor(b / p->steps[1]);
    long s = (long)test_obs_get(sim, ROVER_OBS_STORAGE);
    if (k < 0) k = 0;
    if (k > (long)p->dims[0] - 1) k = (long)p->dims[0] - 1;
    if (j < 0) j = 0;
    if (j > (long)p->dims[1] - 1) j = (long)p->dims[1] - 1;
    if (s < 0) s = 0;
    if (s > (long)p->dims[2] - 1) s = (long)p->dims[2] - 1;
    return p->value[((size_t)k * p->dims[1] + (size_t)j) * p->dims[2] + (size_t)s];
}

/* Bad arguments are refused with a message naming the problem; a failed call changes nothing. */
static void test_refusals(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"traverse_time_min", 2.5}, {"traverse_time_max", 2.5});
    rover_learner *l = make(m, ROVER_LEARNER_Q, ROVER_ACTIONS_MACRO, NULL, 1, 0.1, 0.3);
    rover_learner *prim = make(m, ROVER_LEARNER_Q, ROVER_ACTIONS_PRIMITIVE, NULL, 1, 0.1, 0.3);
    rover_policy *th = NULL;
    CHECK_OK(rover_policy_create_threshold(&th, 5));
    rover_policy *psol = solve(m, ROVER_SOLVER_PRIMITIVE, 0.25, 1.0);
    rover_policy *msol = solve(m, ROVER_SOLVER_MACRO, 0.25, 1.0);

    EXPECT_ERROR(rover_learner_warm_start_policy(NULL, th, 10, 1), ROVER_E_INVALID_ARGUMENT, "learner");
    EXPECT_ERROR(rover_learner_warm_start_policy(l, NULL, 10, 1), ROVER_E_INVALID_ARGUMENT, "policy");
    EXPECT_ERROR(rover_learner_warm_start_policy(l, th, 0, 1), ROVER_E_INVALID_ARGUMENT, "episodes");
    EXPECT_ERROR(rover_learner_warm_start_policy(l, th, ROVER_MAX_EPISODES + 1, 1), ROVER_E_INVALID_ARGUMENT,
                 "episodes");
    EXPECT_ERROR(rover_learner_warm_start_policy(l, psol, 10, 1), ROVER_E_MISMATCH, "primitive actions");
    /* The primitive learner's own greedy policy suits a primitive learner, not a macro one. */
    rover_policy *greedy = NULL;
    CHECK_OK(rover_learner_policy(prim, &greedy));
    EXPECT_ERROR(rover_learner_warm_start_policy(l, greedy, 10, 1), ROVER_E_MISMATCH, "primitive actions");
    CHECK_OK(rover_learner_warm_start_policy(prim, greedy, 10, 1));
    rover_policy_destroy(greedy);

    EXPECT_ERROR(rover_learner_set_potential(NULL, msol), ROVER_E_INVALID_ARGUMENT, "learner");
    EXPECT_ERROR(rover_learner_set_potential(l, th), ROVER_E_INVALID_ARGUMENT, "solver policy");
    double v = -1.0;
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 1));
    EXPECT_ERROR(rover_learner_potential(l, sim, &v), ROVER_E_STATE, "no potential");
    CHECK_OK(rover_learner_set_potential(l, msol));
    EXPECT_ERROR(rover_learner_potential(l, NULL, &v), ROVER_E_INVALID_ARGUMENT, "sim");
    EXPECT_ERROR(rover_learner_potential(l, sim, NULL), ROVER_E_INVALID_ARGUMENT, "out");
    EXPECT_ERROR(rover_learner_potential(NULL, sim, &v), ROVER_E_INVALID_ARGUMENT, "learner");
    CHECK_OK(rover_learner_potential(l, sim, &v));
    /* NULL stops shaping. */
    CHECK_OK(rover_learner_set_potential(l, NULL));
    EXPECT_ERROR(rover_learner_potential(l, sim, &v), ROVER_E_STATE, "no potential");

    /* Another model: its solve, its policies and its simulators are refused. */
    rover_model *other = TEST_MODEL({"traverse_time_min", 2.0}, {"traverse_time_max", 2.0});
    rover_policy *osol = solve(other, ROVER_SOLVER_MACRO, 0.25, 1.0);
    EXPECT_ERROR(rover_learner_set_potential(l, osol), ROVER_E_MISMATCH, "another model");
    EXPECT_ERROR(rover_learner_warm_start_policy(l, osol, 10, 1), ROVER_E_MISMATCH, "another model");
    rover_sim *osim = NULL;
    CHECK_OK(rover_sim_create(&osim, other, 1));
    CHECK_OK(rover_learner_set_potential(l, msol));
    EXPECT_ERROR(rover_learner_potential(l, osim, &v), ROVER_E_MISMATCH, "model");
    rover_model *shorter = TEST_MODEL({"day_length", 10.0});
    rover_abstraction *oa = NULL;
    CHECK_OK(rover_abstraction_create(&oa, shorter, 6, 1, 1, 1));
    rover_policy *otab = NULL;
    int32_t table[60] = {0};
    CHECK_OK(rover_policy_create_tabular(&otab, oa, table, 60));
    EXPECT_ERROR(rover_learner_warm_start_policy(l, otab, 10, 1), ROVER_E_MISMATCH, "abstraction");

    /* A learner that has learned is not warm-started; a failed call left Q alone. */
    double *before = q_of(l);
    for (size_t i = 0; i < values_of(l); ++i) assert_true(before[i] == 0.0);
    CHECK_OK(rover_learner_run(l, 1));
    EXPECT_ERROR(rover_learner_warm_start_policy(l, th, 10, 1), ROVER_E_INVALID_ARGUMENT, "already learned");
    free(before);

    rover_policy_destroy(otab);
    rover_abstraction_destroy(oa);
    rover_model_destroy(shorter);
    rover_sim_destroy(osim);
    rover_policy_destroy(osol);
    rover_model_destroy(other);
    rover_sim_destroy(sim);
    rover_policy_destroy(msol);
    rover_policy_destroy(psol);
    rover_policy_destroy(th);
    rover_learner_destroy(prim);
    rover_learner_destroy(l);
    rover_model_destroy(m);
}

/*
 * A warm start from threshold 5 over the macro actions of the default model:
 * every Q value is the mean, over the days where its pair occurs, of the
 * return from the pair's first occurrence on, recomputed here from the same
 * days; pairs that never occur keep initial_q. Over the primitive actions
 * the start pair's value is the mean total return, as rover_evaluate gives it.
 */
static void test_warm_start_threshold(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
    rover_policy *th = NULL;
    CHECK_OK(rover_policy_create_threshold(&th, 5));
    const uint64_t episodes = 300, seed = 11;
    const double initial = 3.5;

    rover_learner *l = make(m, ROVER_LEARNER_SARSA, ROVER_ACTIONS_MACRO, a, 1, 0.01, 0.3);
    CHECK_OK(rover_learner_set(l, "initial_q", initial));
    CHECK_OK(rover_learner_warm_start_policy(l, th, episodes, seed));
    size_t n = values_of(l);
    double *q = q_of(l);
    double *sum = calloc(n, sizeof *sum);
    uint64_t *count = calloc(n, sizeof *count), *stamp = calloc(n, sizeof *stamp);
    assert_non_null(sum);
    assert_non_null(count);
    assert_non_null(stamp);
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, seed));
    size_t pairs[256];
    double rewards[256];
    int first[256];
    for (uint64_t e = 0; e < episodes; ++e) {
        CHECK_OK(rover_sim_reset(sim, seed, e));
        int done = 0, d = 0;
        while (!done) {
            assert_true(d < 256);
            size_t x = 0;
            CHECK_OK(rover_abstraction_index_sim(a, sim, &x));
            int c = test_obs_get(sim, ROVER_OBS_IMPORTANCE) >= 5 ? ROVER_CHOICE_INVESTIGATE : ROVER_CHOICE_LEAVE;
            pairs[d] = 2 * x + (size_t)c;
            first[d] = stamp[pairs[d]] != e + 1;
            stamp[pairs[d]] = e + 1;
            CHECK_OK(rover_sim_decide(sim, c, &rewards[d], &done));
            ++d;
        }
        double g = 0.0;
        for (int i = d - 1; i >= 0; --i) {
            g += rewards[i];
            if (first[i]) {
                sum[pairs[i]] += g;
                ++count[pairs[i]];
            }
        }
    }
    size_t visited = 0, leaves_kept = 0;
    for (size_t i = 0; i < n; ++i) {
        if (count[i]) {
            ++visited;
            CHECK_DBL_EQ(q[i], sum[i] / (double)count[i]);
        } else {
            CHECK_DBL_EQ(q[i], initial);
            /* Threshold 5 never leaves at importance 5..9: those leave values are untouched. */
            if (i % 2 == 0 && (i / 2) % 10 >= 5) ++leaves_kept;
        }
    }
    assert_true(visited > 30);
    assert_int_equal(leaves_kept, 30);
    uint64_t k = 99;
    CHECK_OK(rover_learner_episodes(l, &k));
    assert_true(k == 0);
    uint64_t *visits = malloc(n * sizeof *visits);
    assert_non_null(visits);
    CHECK_OK(rover_learner_visits(l, visits, n));
    for (size_t i = 0; i < n; ++i) assert_true(visits[i] == 0);
    /* Primitive: the start pair occurs first on every day. */
    rover_learner *p = make(m, ROVER_LEARNER_Q, ROVER_ACTIONS_PRIMITIVE, a, 1, 0.01, 0.3);
    CHECK_OK(rover_learner_warm_start_policy(p, th, episodes, seed));
    CHECK_OK(rover_sim_reset(sim, seed, 0));
    size_t x0 = 0;
    CHECK_OK(rover_abstraction_index_sim(a, sim, &x0));
    double *pq = q_of(p);
    rover_summary ev;
    CHECK_OK(rover_evaluate(m, th, episodes, seed, 1, &ev, NULL, 0));
    /* Investigate starts with a picture; leave is a leave. */
    const int a0 = test_obs_get(sim, ROVER_OBS_IMPORTANCE) >= 5 ? ROVER_ACTION_PICTURE : ROVER_ACTION_LEAVE;
    print_message("start pair value %.6f, evaluation %.6f\n", pq[4 * (x0 * 6) + (size_t)a0], ev.mean);
    assert_true(ev.mean > 10.0);
    CHECK_REL(pq[4 * (x0 * 6) + (size_t)a0], ev.mean, 1e-12);

    free(pq);
    rover_learner_destroy(p);
    free(visits);
    rover_sim_destroy(sim);
    free(stamp);
    free(count);
    free(sum);
    free(q);
    rover_learner_destroy(l);
    rover_policy_destroy(th);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/*
 * The shaped updates by hand: the day of test_learners.c's rules check
 * (three investigations at distinct states, epsilon 0, Q starting at 0),
 * with the potential of a macro solve. Shaped rewards r'_k = r_k + (Phi_{k+1}
 * - Phi_k), Phi_3 = 0, Phi read from rover_solver_value() by solver.h's
 * cell rule (and equal to rover_learner_potential()). Q-learning: Q_k =
 * alpha * r'_k (every next value is still 0); first-visit MC: Q_k = alpha *
 * (r'_k + ... + r'_2). The episode's reported return stays the unshaped one.
 */
static int last_mean_set;
static double last_mean;
static int on_progress(uint64_t done, uint64_t total, double mean_return, double eval, void *user) {
    (void)done;
    (void)total;
    (void)eval;
    (void)user;
    last_mean = mean_return;
    last_mean_set = 1;
    return 0;
}

static void test_shaped_by_hand(void **state) {
    (void)state;
    rover_model *m = TEST_MODEL({"traverse_time_min", 2.5}, {"traverse_time_max", 2.5}, {"traverse_energy_rate", 0.0},
                                {"picture_energy", 0.0}, {"spectrometer_energy", 0.0},
                                {"picture_storage_probability", 0.0});
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
    rover_policy *sol = solve(m, ROVER_SOLVER_MACRO, 0.25, 1.0);
    potential pot = potential_of(m, ROVER_SOLVER_MACRO, 0.25, 1.0);
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 3));
    CHECK_OK(rover_sim_reset(sim, 3, 0));
    rover_learner *probe = make(m, ROVER_LEARNER_Q, ROVER_ACTIONS_MACRO, a, 3, 0.1, 0.0);
    CHECK_OK(rover_learner_set_potential(probe, sol));
    size_t s[3];
    double r[3], ph[4];
    for (int k = 0; k < 3; ++k) {
        int done = -1;
        CHECK_OK(rover_abstraction_index_sim(a, sim, &s[k]));
        ph[k] = phi(&pot, sim);
        double lib = NAN;
        CHECK_OK(rover_learner_potential(probe, sim, &lib));
        CHECK_DBL_EQ(lib, ph[k]);
        CHECK_OK(rover_sim_decide(sim, ROVER_CHOICE_INVESTIGATE, &r[k], &done));
        assert_int_equal(done, k == 2);
    }
    ph[3] = 0.0;
    double lib = NAN;
    CHECK_OK(rover_learner_potential(probe, sim, &lib));
    CHECK_DBL_EQ(lib, 0.0);
    assert_true(s[0] != s[1] && s[1] != s[2] && s[0] != s[2]);
    /* A potential that is not flat, or the check below could not tell shaped from unshaped. */
    assert_true(ph[0] != ph[1] && ph[1] != ph[2] && ph[2] != 0.0);
    double shaped[3];
    for (int k = 0; k < 3; ++k) shaped[k] = r[k] + (ph[k + 1] - ph[k]);
    print_message("Phi %.4f %.4f %.4f; rewards %.4f %.4f %.4f\n", ph[0], ph[1], ph[2], r[0], r[1], r[2]);
    const double alpha = 0.1;

    rover_learner *q = make(m, ROVER_LEARNER_Q, ROVER_ACTIONS_MACRO, a, 3, alpha, 0.0);
    CHECK_OK(rover_learner_set_potential(q, sol));
    last_mean_set = 0;
    CHECK_OK(rover_learner_set_progress(q, on_progress, 1, 0, NULL));
    CHECK_OK(rover_learner_run(q, 1));
    assert_true(last_mean_set);
    CHECK_DBL_EQ(last_mean, (r[0] + r[1]) + r[2]);
    double *qq = q_of(q);
    for (int k = 0; k < 3; ++k) {
        CHECK_DBL_EQ(qq[2 * s[k] + 1], 0.0 + alpha * ((shaped[k] + 0.0) - 0.0));
        CHECK_DBL_EQ(qq[2 * s[k]], 0.0);
    }
    free(qq);

    rover_learner *mc = make(m, ROVER_LEARNER_MC, ROVER_ACTIONS_MACRO, a, 3, alpha, 0.0);
    CHECK_OK(rover_learner_set_potential(mc, sol));
    CHECK_OK(rover_learner_run(mc, 1));
    double *mq = q_of(mc);
    double g = 0.0;
    for (int k = 2; k >= 0; --k) {
        g += shaped[k];
        CHECK_DBL_EQ(mq[2 * s[k] + 1], (1.0 - alpha) * 0.0 + alpha * g);
    }
    /* The shaped return telescopes: G'_0 = G_0 - Phi_0. */
    CHECK_NEAR(g, (r[0] + r[1] + r[2]) - ph[0], 1e-9);
    free(mq);

    /* Without the potential (set, then removed) the learner is the unshaped one. */
    rover_learner *plain = make(m, ROVER_LEARNER_Q, ROVER_ACTIONS_MACRO, a, 3, alpha, 0.0);
    rover_learner *off = make(m, ROVER_LEARNER_Q, ROVER_ACTIONS_MACRO, a, 3, alpha, 0.0);
    CHECK_OK(rover_learner_set_potential(off, sol));
    CHECK_OK(rover_learner_set_potential(off, NULL));
    CHECK_OK(rover_learner_run(plain, 1));
    CHECK_OK(rover_learner_run(off, 1));
    double *pq = q_of(plain), *oq = q_of(off);
    assert_memory_equal(pq, oq, values_of(plain) * sizeof *pq);
    CHECK_DBL_EQ(pq[2 * s[0] + 1], alpha * (r[0] + 0.0));
    free(pq);
    free(oq);

    /* A warm start with a potential set evaluates the shaped returns. */
    rover_learner *w = make(m, ROVER_LEARNER_Q, ROVER_ACTIONS_MACRO, a, 3, alpha, 0.0);
    CHECK_OK(rover_learner_set_potential(w, sol));
    rover_policy *th = NULL;
    CHECK_OK(rover_policy_create_threshold(&th, 0));
    CHECK_OK(rover_learner_warm_start_policy(w, th, 1, 3));
    double *wq = q_of(w);
    g = 0.0;
    for (int k = 2; k >= 0; --k) {
        g += shaped[k];
        CHECK_DBL_EQ(wq[2 * s[k] + 1], g / 1.0);
    }
    free(wq);

    rover_policy_destroy(th);
    rover_learner_destroy(w);
    rover_learner_destroy(plain);
    rover_learner_destroy(off);
    rover_learner_destroy(mc);
    rover_learner_destroy(q);
    rover_learner_destroy(probe);
    rover_sim_destroy(sim);
    free(pot.value);
    rover_policy_destroy(sol);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

/*
 * A shaped SARSA run over the primitive actions of the default model, split
 * by a save and a load (the potential set again: files do not carry it),
 * ends with the Q table of the uninterrupted run; and shaping changes Q.
 */
static void test_shaped_resume(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_policy *sol = solve(m, ROVER_SOLVER_PRIMITIVE, 0.0625, 0.4);
    rover_learner *whole = make(m, ROVER_LEARNER_SARSA, ROVER_ACTIONS_PRIMITIVE, NULL, 4, 0.05, 0.2);
    CHECK_OK(rover_learner_set_potential(whole, sol));
    CHECK_OK(rover_learner_run(whole, 600));
    rover_learner *half = make(m, ROVER_LEARNER_SARSA, ROVER_ACTIONS_PRIMITIVE, NULL, 4, 0.05, 0.2);
    CHECK_OK(rover_learner_set_potential(half, sol));
    CHECK_OK(rover_learner_run(half, 250));
    char dir[256], path[320];
    test_mkdtemp(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/shaped.json", dir);
    CHECK_OK(rover_learner_save(half, path));
    rover_learner *loaded = NULL;
    CHECK_OK(rover_learner_load(&loaded, m, path, 0));
    CHECK_OK(rover_learner_set_potential(loaded, sol));
    CHECK_OK(rover_learner_run(loaded, 350));
    double *a = q_of(whole), *b = q_of(loaded);
    assert_memory_equal(a, b, values_of(whole) * sizeof *a);
    rover_learner *plain = make(m, ROVER_LEARNER_SARSA, ROVER_ACTIONS_PRIMITIVE, NULL, 4, 0.05, 0.2);
    CHECK_OK(rover_learner_run(plain, 600));
    double *c = q_of(plain);
    assert_true(memcmp(a, c, values_of(whole) * sizeof *a) != 0);
    free(a);
    free(b);
    free(c);
    remove(path);
    test_rmdir(dir);
    rover_learner_destroy(plain);
    rover_learner_destroy(loaded);
    rover_learner_destroy(half);
    rover_learner_destroy(whole);
    rover_policy_destroy(sol);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_warm_start_threshold),
        cmocka_unit_test(test_shaped_by_hand),
        cmocka_unit_test(test_shaped_resume),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
