/*
 * The solver on the model variants (docs/solver.md, "The variants"): K
 * candidate sites and the hidden difficulty. Only properties that must hold
 * are checked: the orderings of the bounds that the arguments of
 * docs/solver.md prove (more candidates cannot lower the bound, hiding the
 * difficulty cannot raise it), the lower bound below the upper, no threshold
 * policy significantly above the variant's upper bound, and the policy's
 * fit to its own variant only. Coarse grids keep it fast.
 */
#define ROVER_MDP_EXPERIMENTAL
#include "test_common.h"

#include <rover-mdp/experimental.h>

#define EPISODES 1000

typedef struct bracket {
    double upper;
    rover_summary lower;
} bracket;

static rover_model *variant(int k, int hidden) {
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    CHECK_OK(rover_model_set(m, "candidate_sites", k));
    CHECK_OK(rover_model_set(m, "hidden_difficulty", hidden));
    return m;
}

static rover_solver *solved(const rover_model *m, int actions, uint32_t threads) {
    rover_solver_options o;
    CHECK_OK(rover_solver_options_init(&o, ROVER_SOLVER_OPTIONS_VERSION));
    o.actions = actions;
    o.time_step = 0.1;
    o.battery_step = 1.0;
    o.threads = threads;
    rover_solver *s = NULL;
    CHECK_OK(rover_solver_create(&s, m, &o));
    CHECK_OK(rover_solver_run(s, NULL, NULL));
    return s;
}

static bracket solve_bracket(int k, int hidden, int actions) {
    rover_model *m = variant(k, hidden);
    rover_solver *s = solved(m, actions, 2);
    bracket b;
    CHECK_OK(rover_solver_upper(s, &b.upper));
    CHECK_OK(rover_solver_lower(s, EPISODES, 5, 2, &b.lower));
    rover_solver_destroy(s);
    rover_model_destroy(m);
    return b;
}

/* Rounding of the sums, far below any difference that matters. */
#define SLACK(x) (1e-9 * fabs(x))

static void orderings(int actions) {
    const bracket b1 = solve_bracket(1, 0, actions), b2 = solve_bracket(2, 0, actions);
    const bracket h1 = solve_bracket(1, 1, actions), h2 = solve_bracket(2, 1, actions);
    /* More candidates: the expected maximum of K bounds is at least one's. */
    assert_true(b2.upper >= b1.upper - SLACK(b1.upper));
    assert_true(h2.upper >= h1.upper - SLACK(h1.upper));
    /* Hiding the difficulty: the belief's bound is at most the belief's
       average of the observed bounds. */
    assert_true(h1.upper <= b1.upper + SLACK(b1.upper));
    assert_true(h2.upper <= b2.upper + SLACK(b2.upper));
    /* The greedy policy chooses the candidate: its K = 2 value is above the
       K = 1 value (by about 40 on this grid, against standard errors of 0.8). */
    assert_true(b2.lower.mean > b1.lower.mean + 4 * hypot(b1.lower.se, b2.lower.se));
    assert_true(h2.lower.mean > h1.lower.mean + 4 * hypot(h1.lower.se, h2.lower.se));
    const bracket *all[] = {&b1, &b2, &h1, &h2};
    for (int i = 0; i < 4; ++i) assert_true(all[i]->lower.mean <= all[i]->upper + 4 * all[i]->lower.se);
}

static void macro_orderings(void **state) {
    (void)state;
    orderings(ROVER_SOLVER_MACRO);
}

static void primitive_orderings(void **state) {
    (void)state;
    orderings(ROVER_SOLVER_PRIMITIVE);
}

/* The upper bound holds for every policy, so for each threshold policy (on
   the default candidate) up to its Monte Carlo error. */
static void no_threshold_above_the_bound(void **state) {
    (void)state;
    static const int ks[] = {2, 4, 1, 3};
    static const int hs[] = {0, 1, 1, 0};
    static const double rhos[] = {0, 0, 0.5, 0.7};
    for (int v = 0; v < 4; ++v) {
        rover_model *m = variant(ks[v], hs[v]);
        CHECK_OK(rover_model_set(m, "candidate_importance_correlation", rhos[v]));
        rover_solver *s = solved(m, ROVER_SOLVER_MACRO, 2);
        double upper = NAN;
        CHECK_OK(rover_solver_upper(s, &upper));
        for (int t = 0; t <= 9; ++t) {
            rover_policy *p = NULL;
            CHECK_OK(rover_policy_create_threshold(&p, t));
            rover_summary sum;
            CHECK_OK(rover_evaluate(m, p, EPISODES / 2, 11 + (uint64_t)t, 2, &sum, NULL, 0));
            assert_true(sum.mean <= upper + 4 * sum.se);
            rover_policy_destroy(p);
        }
        rover_solver_destroy(s);
        rover_model_destroy(m);
    }
}

/* One cell per thread in a fixed order: the bound does not depend on the
   thread count, on the variants too. */
static void threads_do_not_change_the_bound(void **state) {
    (void)state;
    rover_model *m = variant(3, 1);
    rover_solver *a = solved(m, ROVER_SOLVER_PRIMITIVE, 1), *b = solved(m, ROVER_SOLVER_PRIMITIVE, 2);
    double ua = NAN, ub = NAN;
    CHECK_OK(rover_solver_upper(a, &ua));
    CHECK_OK(rover_solver_upper(b, &ub));
    assert_true(ua == ub);
    rover_summary la, lb;
    CHECK_OK(rover_solver_lower(a, 500, 3, 1, &la));
    CHECK_OK(rover_solver_lower(b, 500, 3, 2, &lb));
    assert_true(la.mean == lb.mean);
    rover_solver_destroy(a);
    rover_solver_destroy(b);
    rover_model_destroy(m);
}

/* A variant's solver policy acts on its own variant only. */
static void policy_fits_its_variant(void **state) {
    (void)state;
    rover_model *h = variant(2, 1), *base = variant(1, 0);
    rover_solver *s = solved(h, ROVER_SOLVER_PRIMITIVE, 2);
    rover_policy *p = NULL;
    CHECK_OK(rover_solver_policy(s, &p));
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, h, 1));
    int a = -1;
    CHECK_OK(rover_policy_act(p, sim, &a));
    assert_true(a >= ROVER_ACTION_LEAVE && a <= ROVER_ACTION_WAIT);
    rover_sim_destroy(sim);
    CHECK_OK(rover_sim_create(&sim, base, 1));
    EXPECT_ERROR(rover_policy_act(p, sim, &a), ROVER_E_MISMATCH, "solved for");
    rover_summary sum;
    EXPECT_ERROR(rover_evaluate(base, p, 10, 1, 1, &sum, NULL, 0), ROVER_E_MISMATCH, "solved for");
    rover_model *q = variant(2, 1);
    CHECK_OK(rover_model_set(q, "difficulty_indication_accuracy", 0.9));
    EXPECT_ERROR(rover_evaluate(q, p, 10, 1, 1, &sum, NULL, 0), ROVER_E_MISMATCH, "difficulty_indication_accuracy");
    CHECK_OK(rover_model_set(q, "difficulty_indication_accuracy", 0.6));
    CHECK_OK(rover_model_set(q, "candidate_importance_correlation", 0.25));
    EXPECT_ERROR(rover_evaluate(q, p, 10, 1, 1, &sum, NULL, 0), ROVER_E_MISMATCH, "candidate_importance_correlation");
    EXPECT_ERROR(rover_solver_export(s, "solver-variant.mdp"), ROVER_E_INVALID_ARGUMENT, "base model only");
    rover_sim_destroy(sim);
    rover_policy_destroy(p);
    rover_solver_destroy(s);
    rover_model_destroy(q);
    rover_model_destroy(h);
    rover_model_destroy(base);
}

/* A variant's solver policy saves (solver-policy file version 2) and loads
   back to the same policy: the same returns on the same episodes, with
   several candidates (the choice reads the values per type), a correlated
   importance and the hidden difficulty; the file refuses another model. */
static void variant_policy_file_round_trip(void **state) {
    (void)state;
    const int cases[][3] = {{3, 0, 0}, {1, 1, 0}, {2, 1, 1}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
        rover_model *m = variant(cases[c][0], cases[c][1]);
        if (cases[c][2]) CHECK_OK(rover_model_set(m, "candidate_importance_correlation", 0.5));
        for (int actions = ROVER_SOLVER_MACRO; actions <= ROVER_SOLVER_PRIMITIVE; ++actions) {
            rover_solver *s = solved(m, actions, 1);
            rover_policy *p = NULL, *back = NULL;
            CHECK_OK(rover_solver_policy(s, &p));
            CHECK_OK(rover_policy_save(p, m, "solver-variant-policy.bin"));
            CHECK_OK(rover_policy_load(&back, m, "solver-variant-policy.bin", 0));
            double ra[300], rb[300];
            rover_summary sa, sb;
            CHECK_OK(rover_evaluate(m, p, 300, 17, 1, &sa, ra, 300));
            CHECK_OK(rover_evaluate(m, back, 300, 17, 1, &sb, rb, 300));
            assert_memory_equal(ra, rb, sizeof ra);
            rover_model *base = variant(1, 0);
            rover_policy *wrong = NULL;
            EXPECT_ERROR(rover_policy_load(&wrong, base, "solver-variant-policy.bin", 0), ROVER_E_MISMATCH, "fingerprint");
            assert_null(wrong);
            rover_model_destroy(base);
            rover_policy_destroy(back);
            rover_policy_destroy(p);
            rover_solver_destroy(s);
        }
        rover_model_destroy(m);
    }
}

/* Options version 2 carries the cap N of the hidden difficulty's belief;
   a version 1 caller's struct is neither read nor written past its end and
   gets N = 6. */
static void belief_runs_option(void **state) {
    (void)state;
    union {
        rover_solver_options o;
        unsigned char bytes[sizeof(rover_solver_options)];
    } u;
    memset(u.bytes, 0xab, sizeof u.bytes);
    CHECK_OK(rover_solver_options_init(&u.o, 1));
    assert_int_equal(u.o.version, 1);
    assert_true(u.o.time_step == 0.03125);
    const size_t end = offsetof(rover_solver_options, belief_runs);
    for (size_t i = end; i < end + sizeof u.o.belief_runs; ++i) assert_int_equal(u.bytes[i], 0xab);
    rover_solver_options o2;
    CHECK_OK(rover_solver_options_init(&o2, ROVER_SOLVER_OPTIONS_VERSION));
    assert_int_equal(o2.version, 2);
    assert_int_equal(o2.belief_runs, 6);
    EXPECT_ERROR(rover_solver_options_init(&o2, 3), ROVER_E_INVALID_ARGUMENT, "version");

    rover_model *h = variant(1, 1);
    u.o.actions = o2.actions = ROVER_SOLVER_MACRO;
    u.o.time_step = o2.time_step = 0.1;
    u.o.battery_step = o2.battery_step = 1.0;
    rover_solver *v1 = NULL, *v2 = NULL, *n1 = NULL, *bad = NULL;
    CHECK_OK(rover_solver_create(&v1, h, &u.o));  /* belief_runs holds 0xabababab: not read */
    CHECK_OK(rover_solver_create(&v2, h, &o2));
    o2.belief_runs = 1;
    CHECK_OK(rover_solver_create(&n1, h, &o2));
    double a = NAN, b = NAN, c = NAN;
    CHECK_OK(rover_solver_run(v1, NULL, NULL));
    CHECK_OK(rover_solver_run(v2, NULL, NULL));
    CHECK_OK(rover_solver_run(n1, NULL, NULL));
    CHECK_OK(rover_solver_upper(v1, &a));
    CHECK_OK(rover_solver_upper(v2, &b));
    CHECK_OK(rover_solver_upper(n1, &c));
    assert_true(a == b);  /* version 1 solves with N = 6 */
    assert_true(c != b);  /* N is used */
    o2.belief_runs = 0;
    EXPECT_ERROR(rover_solver_create(&bad, h, &o2), ROVER_E_INVALID_ARGUMENT, "belief_runs");
    o2.belief_runs = 65;
    EXPECT_ERROR(rover_solver_create(&bad, h, &o2), ROVER_E_INVALID_ARGUMENT, "belief_runs");
    assert_null(bad);
    rover_solver_destroy(v1);
    rover_solver_destroy(v2);
    rover_solver_destroy(n1);
    rover_model_destroy(h);
}

/* An indication that is always right (q = 1) makes the hidden model the
   observed one: every belief is certain, a failed run leaves it so, and the
   cap's revealing reveals nothing. The bounds agree (with K = 1: with more
   candidates the hidden solve's choice does not see the candidates'
   difficulties, which the rover with q = 1 only learns on arrival). */
static void certain_indication_is_the_observed_model(void **state) {
    (void)state;
    rover_model *h = variant(1, 1), *b = variant(1, 0);
    CHECK_OK(rover_model_set(h, "difficulty_indication_accuracy", 1.0));
    rover_solver *sh = solved(h, ROVER_SOLVER_MACRO, 2), *sb = solved(b, ROVER_SOLVER_MACRO, 2);
    double uh = NAN, ub = NAN;
    CHECK_OK(rover_solver_upper(sh, &uh));
    CHECK_OK(rover_solver_upper(sb, &ub));
    CHECK_NEAR(uh, ub, SLACK(ub));
    rover_solver_destroy(sh);
    rover_solver_destroy(sb);
    rover_model_destroy(h);
    rover_model_destroy(b);
}

/* rho = 1: every candidate has the importance of the site left, so from a
   start site of importance 0 every site of the day is worth nothing: the
   bound (through the correlated departure values) is exactly 0. */
static void full_correlation_from_a_worthless_site(void **state) {
    (void)state;
    static const int ks[] = {1, 3};
    for (int v = 0; v < 2; ++v) {
        rover_model *m = variant(ks[v], 0);
        CHECK_OK(rover_model_set(m, "candidate_importance_correlation", 1.0));
        for (int actions = ROVER_SOLVER_MACRO; actions <= ROVER_SOLVER_PRIMITIVE; ++actions) {
            rover_solver *s = solved(m, actions, 2);
            double upper = NAN;
            CHECK_OK(rover_solver_upper(s, &upper));
            assert_true(upper == 0.0);
            rover_solver_destroy(s);
        }
        rover_model_destroy(m);
    }
}

/* rover_policy_candidate: stepping a K = 3 primitive solver policy through
   the C API (act, depart, candidate, leave_to) reproduces the evaluation
   engine's returns episode by episode; a threshold policy names the default
   candidate (the most important, the lowest index). */
static void candidate_choice_through_the_api(void **state) {
    (void)state;
    rover_model *m = variant(3, 1);
    rover_solver *s = solved(m, ROVER_SOLVER_PRIMITIVE, 2);
    rover_policy *p = NULL, *t = NULL;
    CHECK_OK(rover_solver_policy(s, &p));
    CHECK_OK(rover_policy_create_threshold(&t, 4));
    double engine[20];
    rover_summary sum;
    CHECK_OK(rover_evaluate(m, p, 20, 9, 1, &sum, engine, 20));
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 9));
    size_t c = 99;
    EXPECT_ERROR(rover_policy_candidate(p, sim, &c), ROVER_E_STATE, "not choosing");
    int chosen_other = 0;
    for (uint64_t e = 0; e < 20; ++e) {
        CHECK_OK(rover_sim_reset(sim, 9, e));
        double total = 0.0, r = 0.0;
        int done = 0;
        while (!done) {
            int a = -1;
            CHECK_OK(rover_policy_act(p, sim, &a));
            if (a != ROVER_ACTION_LEAVE) {
                CHECK_OK(rover_sim_step(sim, a, &r, &done));
                total += r;
                continue;
            }
            int departed = 0;
            CHECK_OK(rover_sim_depart(sim, &departed, &r, &done));
            total += r;
            if (!departed) continue;
            double cand[ROVER_MAX_CANDIDATES * ROVER_CANDIDATE_SIZE];
            size_t n = 0, dflt = 0, mine = 0;
            CHECK_OK(rover_sim_candidates(sim, cand, sizeof cand / sizeof cand[0], &n));
            for (size_t i = 1; i < n; ++i) {
                if (cand[i * ROVER_CANDIDATE_SIZE + ROVER_CANDIDATE_IMPORTANCE] >
                    cand[dflt * ROVER_CANDIDATE_SIZE + ROVER_CANDIDATE_IMPORTANCE]) {
                    dflt = i;
                }
            }
            CHECK_OK(rover_policy_candidate(t, sim, &c));
            assert_int_equal(c, dflt);
            CHECK_OK(rover_policy_candidate(p, sim, &mine));
            assert_true(mine < n);
            chosen_other += mine != dflt;
            CHECK_OK(rover_sim_leave_to(sim, mine, &r, &done));
            total += r;
        }
        assert_true(total == engine[e]);
    }
    /* The solver's choice is not the default rule's. */
    assert_true(chosen_other > 0);
    rover_sim_destroy(sim);
    rover_policy_destroy(t);
    rover_policy_destroy(p);
    rover_solver_destroy(s);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(macro_orderings),
        cmocka_unit_test(primitive_orderings),
        cmocka_unit_test(no_threshold_above_the_bound),
        cmocka_unit_test(threads_do_not_change_the_bound),
        cmocka_unit_test(policy_fits_its_variant),
        cmocka_unit_test(variant_policy_file_round_trip),
        cmocka_unit_test(belief_runs_option),
        cmocka_unit_test(certain_indication_is_the_observed_model),
        cmocka_unit_test(full_correlation_from_a_worthless_site),
        cmocka_unit_test(candidate_choice_through_the_api),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
