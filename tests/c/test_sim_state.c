/*
 * Copyable simulator state (sim.h, since 1.2): rover_sim_clone(),
 * rover_sim_save_state() and rover_sim_restore_state(). A copy or a restored
 * state must continue bit for bit as the original would, random stream
 * included; a state from another model or an altered one is refused.
 */
#include "test_common.h"

/* One step of a trajectory, compared bit for bit. */
typedef struct step_rec {
    double reward;
    int done;
    double obs[ROVER_OBS_SIZE];
} step_rec;

#define MAX_TRAJ 4096

/* Steps with actions drawn from *rng until the day ends (or max steps);
   returns the number of steps recorded. Mixed primitive steps and decisions,
   so every random draw of the model is exercised. */
static size_t run(rover_sim *sim, uint64_t rng, step_rec *out, size_t max) {
    size_t n = 0;
    while (n < max && !test_is_done(sim)) {
        uint64_t r = test_rand(&rng);
        step_rec *s = &out[n++];
        memset(s, 0, sizeof *s);
        if (r % 7 == 0) {
            CHECK_OK(rover_sim_decide(sim, (int)((r >> 8) & 1), &s->reward, &s->done));
        } else {
            CHECK_OK(rover_sim_step(sim, (int)((r >> 8) % ROVER_ACTION_COUNT), &s->reward, &s->done));
        }
        CHECK_OK(rover_sim_observe(sim, s->obs, ROVER_OBS_SIZE));
    }
    return n;
}

static void same_trajectory(const step_rec *a, size_t na, const step_rec *b, size_t nb) {
    assert_int_equal(na, nb);
    assert_true(na > 0);
    assert_memory_equal(a, b, na * sizeof *a);
}

/* Everything observable of a simulator, for "nothing changed" checks. */
typedef struct sim_view {
    double obs[ROVER_OBS_SIZE];
    double total;
    uint64_t steps;
    int done;
} sim_view;

static sim_view view(const rover_sim *sim) {
    sim_view v;
    memset(&v, 0, sizeof v);
    CHECK_OK(rover_sim_observe(sim, v.obs, ROVER_OBS_SIZE));
    CHECK_OK(rover_sim_total_reward(sim, &v.total));
    CHECK_OK(rover_sim_step_count(sim, &v.steps));
    CHECK_OK(rover_sim_is_done(sim, &v.done));
    return v;
}

static void advance(rover_sim *sim, uint64_t rng, int steps) {
    for (int i = 0; i < steps && !test_is_done(sim); ++i) {
        test_step(sim, (int)(test_rand(&rng) % ROVER_ACTION_COUNT), -1);
    }
}

static step_rec traj_a[MAX_TRAJ], traj_b[MAX_TRAJ];

static void clone_continues_as_the_original(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    for (uint64_t seed = 1; seed <= 20; ++seed) {
        rover_sim *sim = NULL;
        CHECK_OK(rover_sim_create(&sim, m, seed));
        CHECK_OK(rover_sim_reset(sim, seed, seed * 3));
        advance(sim, seed, (int)(seed % 9));
        rover_sim *copy = NULL;
        CHECK_OK(rover_sim_clone(&copy, sim));
        sim_view v0 = view(sim), v1 = view(copy);
        assert_memory_equal(&v0, &v1, sizeof v0);
        size_t na = run(sim, seed * 77, traj_a, MAX_TRAJ);
        size_t nb = run(copy, seed * 77, traj_b, MAX_TRAJ);
        same_trajectory(traj_a, na, traj_b, nb);
        /* The episode bookkeeping is copied too: the next episode is the same. */
        CHECK_OK(rover_sim_reset_next(sim));
        CHECK_OK(rover_sim_reset_next(copy));
        na = run(sim, seed, traj_a, MAX_TRAJ);
        nb = run(copy, seed, traj_b, MAX_TRAJ);
        same_trajectory(traj_a, na, traj_b, nb);
        rover_sim_destroy(copy);
        rover_sim_destroy(sim);
    }
    rover_model_destroy(m);
}

static void clone_is_independent(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_sim *sim = NULL, *copy = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 4));
    advance(sim, 9, 3);
    CHECK_OK(rover_sim_clone(&copy, sim));
    sim_view before = view(sim);
    /* Driving the copy to the end of its day, and destroying the model, leave
       the original where it was. */
    run(copy, 5, traj_b, MAX_TRAJ);
    rover_model_destroy(m);
    sim_view after = view(sim);
    assert_memory_equal(&before, &after, sizeof before);
    /* And the original, run alone, matches a fresh replay of the same path. */
    rover_sim_destroy(copy);
    CHECK_OK(rover_sim_clone(&copy, sim));
    size_t na = run(sim, 6, traj_a, MAX_TRAJ);
    size_t nb = run(copy, 6, traj_b, MAX_TRAJ);
    same_trajectory(traj_a, na, traj_b, nb);
    rover_sim_destroy(copy);
    rover_sim_destroy(sim);
}

static void restore_replays_from_the_saved_point(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_sim *sim = NULL, *other = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 11));
    CHECK_OK(rover_sim_create(&other, m, 999));
    for (int k = 0; k < 12; ++k) {
        CHECK_OK(rover_sim_reset(sim, 11, (uint64_t)k));
        advance(sim, (uint64_t)k + 1, k);
        rover_sim_state saved;
        CHECK_OK(rover_sim_save_state(sim, &saved));
        sim_view v0 = view(sim);
        size_t na = run(sim, 100 + (uint64_t)k, traj_a, MAX_TRAJ);
        /* Branch elsewhere, then come back: the same actions replay the same steps. */
        CHECK_OK(rover_sim_restore_state(sim, &saved));
        sim_view v1 = view(sim);
        assert_memory_equal(&v0, &v1, sizeof v0);
        run(sim, 555, traj_b, MAX_TRAJ);
        CHECK_OK(rover_sim_restore_state(sim, &saved));
        size_t nb = run(sim, 100 + (uint64_t)k, traj_b, MAX_TRAJ);
        same_trajectory(traj_a, na, traj_b, nb);
        /* Into another simulator of the same model, whatever its seed: the
           state's seed and episode come along (reset_next continues them). */
        rover_sim_state copy = saved; /* a plain value: assignment copies it */
        CHECK_OK(rover_sim_restore_state(other, &copy));
        nb = run(other, 100 + (uint64_t)k, traj_b, MAX_TRAJ);
        same_trajectory(traj_a, na, traj_b, nb);
        CHECK_OK(rover_sim_reset_next(sim));
        CHECK_OK(rover_sim_reset_next(other));
        na = run(sim, 3, traj_a, MAX_TRAJ);
        nb = run(other, 3, traj_b, MAX_TRAJ);
        same_trajectory(traj_a, na, traj_b, nb);
    }
    rover_sim_destroy(other);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

static void equal_model_is_accepted(void **state) {
    (void)state;
    rover_model *a = TEST_MODEL({"day_length", 10});
    rover_model *b = TEST_MODEL({"day_length", 10});
    rover_sim *sa = NULL, *sb = NULL;
    CHECK_OK(rover_sim_create(&sa, a, 1));
    CHECK_OK(rover_sim_create(&sb, b, 2));
    advance(sa, 3, 4);
    rover_sim_state s;
    CHECK_OK(rover_sim_save_state(sa, &s));
    CHECK_OK(rover_sim_restore_state(sb, &s));
    size_t na = run(sa, 8, traj_a, MAX_TRAJ);
    size_t nb = run(sb, 8, traj_b, MAX_TRAJ);
    same_trajectory(traj_a, na, traj_b, nb);
    rover_sim_destroy(sa);
    rover_sim_destroy(sb);
    rover_model_destroy(a);
    rover_model_destroy(b);
}

static void finished_episode_round_trips(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 2));
    run(sim, 1, traj_a, MAX_TRAJ);
    assert_int_equal(test_is_done(sim), 1);
    rover_sim_state s;
    CHECK_OK(rover_sim_save_state(sim, &s));
    CHECK_OK(rover_sim_reset(sim, 2, 1));
    assert_int_equal(test_is_done(sim), 0);
    CHECK_OK(rover_sim_restore_state(sim, &s));
    assert_int_equal(test_is_done(sim), 1);
    EXPECT_STATUS(rover_sim_step(sim, ROVER_ACTION_WAIT, NULL, NULL), ROVER_E_STATE);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

static void refused_states_change_nothing(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_model *other = TEST_MODEL({"day_length", 9});
    rover_sim *sim = NULL, *osim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 3));
    CHECK_OK(rover_sim_create(&osim, other, 3));
    advance(sim, 2, 5);
    advance(osim, 2, 2);
    rover_sim_state mine, foreign;
    CHECK_OK(rover_sim_save_state(sim, &mine));
    CHECK_OK(rover_sim_save_state(osim, &foreign));
    advance(sim, 4, 3);
    sim_view before = view(sim);

    EXPECT_ERROR(rover_sim_restore_state(sim, &foreign), ROVER_E_MISMATCH, "fingerprint");
    /* Every single-bit change anywhere in the value is caught. */
    for (int w = 0; w < ROVER_SIM_STATE_WORDS; ++w) {
        for (int b = 0; b < 64; b += 7) {
            rover_sim_state bad = mine;
            bad.words[w] ^= (uint64_t)1 << b;
            int rc = rover_sim_restore_state(sim, &bad);
            assert_true(rc == ROVER_E_INVALID_ARGUMENT || rc == ROVER_E_MISMATCH);
        }
    }
    rover_sim_state zero;
    memset(&zero, 0, sizeof zero);
    EXPECT_ERROR(rover_sim_restore_state(sim, &zero), ROVER_E_INVALID_ARGUMENT, "not a saved simulator state");
    EXPECT_ERROR(rover_sim_restore_state(sim, NULL), ROVER_E_INVALID_ARGUMENT, "state");
    EXPECT_ERROR(rover_sim_restore_state(NULL, &mine), ROVER_E_INVALID_ARGUMENT, "sim");
    EXPECT_ERROR(rover_sim_save_state(sim, NULL), ROVER_E_INVALID_ARGUMENT, "out");
    EXPECT_ERROR(rover_sim_save_state(NULL, &mine), ROVER_E_INVALID_ARGUMENT, "sim");
    rover_sim *out = (rover_sim *)&out;
    EXPECT_ERROR(rover_sim_clone(&out, NULL), ROVER_E_INVALID_ARGUMENT, "sim");
    assert_ptr_equal(out, (rover_sim *)&out);
    EXPECT_ERROR(rover_sim_clone(NULL, sim), ROVER_E_INVALID_ARGUMENT, "out");
    sim_view after = view(sim);
    assert_memory_equal(&before, &after, sizeof before);
    /* The good value still restores after all that. */
    CHECK_OK(rover_sim_restore_state(sim, &mine));
    rover_sim_destroy(osim);
    rover_sim_destroy(sim);
    rover_model_destroy(other);
    rover_model_destroy(m);
}

static void save_does_not_move_the_simulator(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_sim *a = NULL, *b = NULL;
    CHECK_OK(rover_sim_create(&a, m, 8));
    CHECK_OK(rover_sim_create(&b, m, 8));
    rover_sim_state s;
    for (int i = 0; i < 50; ++i) CHECK_OK(rover_sim_save_state(a, &s));
    size_t na = run(a, 1, traj_a, MAX_TRAJ);
    size_t nb = run(b, 1, traj_b, MAX_TRAJ);
    same_trajectory(traj_a, na, traj_b, nb);
    rover_sim_destroy(a);
    rover_sim_destroy(b);
    rover_model_destroy(m);
}

static void reseed_keeps_the_state_and_changes_the_future(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_sim *a = NULL, *b = NULL, *fresh = NULL;
    CHECK_OK(rover_sim_create(&a, m, 1));
    CHECK_OK(rover_sim_create(&b, m, 2));
    CHECK_OK(rover_sim_create(&fresh, m, 0));
    /* At the start state, reseeding to (s, e) is exactly rover_sim_reset(s, e). */
    CHECK_OK(rover_sim_reseed(a, 77, 5));
    CHECK_OK(rover_sim_reset(fresh, 77, 5));
    size_t na = run(a, 4, traj_a, MAX_TRAJ);
    size_t nb = run(fresh, 4, traj_b, MAX_TRAJ);
    same_trajectory(traj_a, na, traj_b, nb);
    CHECK_OK(rover_sim_reset_next(a));
    CHECK_OK(rover_sim_reset_next(fresh));
    na = run(a, 5, traj_a, MAX_TRAJ);
    nb = run(fresh, 5, traj_b, MAX_TRAJ);
    same_trajectory(traj_a, na, traj_b, nb);

    /* Mid-episode: the state stays, and equal reseeds give equal futures. */
    CHECK_OK(rover_sim_reset(a, 3, 0));
    advance(a, 8, 6);
    rover_sim_state saved;
    CHECK_OK(rover_sim_save_state(a, &saved));
    sim_view before = view(a);
    CHECK_OK(rover_sim_restore_state(b, &saved));
    CHECK_OK(rover_sim_reseed(a, 1000, 0));
    CHECK_OK(rover_sim_reseed(b, 1000, 0));
    sim_view after = view(a);
    assert_memory_equal(&before, &after, sizeof before);
    na = run(a, 9, traj_a, MAX_TRAJ);
    nb = run(b, 9, traj_b, MAX_TRAJ);
    same_trajectory(traj_a, na, traj_b, nb);
    /* Different streams give different futures: over 20 streams, the leave
       draws (importance, difficulty, duration) cannot all agree. */
    int differ = 0;
    for (uint64_t k = 0; k < 20; ++k) {
        CHECK_OK(rover_sim_restore_state(a, &saved));
        CHECK_OK(rover_sim_restore_state(b, &saved));
        CHECK_OK(rover_sim_reseed(b, 2000 + k, 0));
        double ra = test_step(a, ROVER_ACTION_LEAVE, -1), rb = test_step(b, ROVER_ACTION_LEAVE, -1);
        test_obs oa = test_observe(a), ob = test_observe(b);
        if (memcmp(&oa, &ob, sizeof oa) != 0 || ra != rb) ++differ;
    }
    assert_true(differ >= 15);
    EXPECT_ERROR(rover_sim_reseed(NULL, 1, 1), ROVER_E_INVALID_ARGUMENT, "sim");
    rover_sim_destroy(a);
    rover_sim_destroy(b);
    rover_sim_destroy(fresh);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(clone_continues_as_the_original),
        cmocka_unit_test(clone_is_independent),
        cmocka_unit_test(restore_replays_from_the_saved_point),
        cmocka_unit_test(equal_model_is_accepted),
        cmocka_unit_test(finished_episode_round_trips),
        cmocka_unit_test(refused_states_change_nothing),
        cmocka_unit_test(save_does_not_move_the_simulator),
        cmocka_unit_test(reseed_keeps_the_state_and_changes_the_future),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
