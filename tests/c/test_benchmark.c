/*
 * The benchmark protocol (rover-mdp/benchmark.h) and the batch's time limit
 * (rover_batch_truncate), experimental tier: the reserved seeds, the
 * benchmark's episodes against plain evaluations of each stream, and a
 * truncated batch environment against a simulator reset by hand.
 */
#define ROVER_MDP_EXPERIMENTAL
#include "test_common.h"

#include <rover-mdp/experimental.h>

static void reserved_seeds(void **state) {
    (void)state;
    uint64_t first = 0;
    uint32_t count = 0;
    CHECK_OK(rover_benchmark_seeds(&first, &count));
    assert_true(first == ROVER_BENCHMARK_SEED && count == ROVER_BENCHMARK_STREAMS);
    CHECK_OK(rover_benchmark_seeds(NULL, NULL));
    int r = -1;
    CHECK_OK(rover_benchmark_reserved(first, &r));
    assert_int_equal(r, 1);
    CHECK_OK(rover_benchmark_reserved(first + count - 1, &r));
    assert_int_equal(r, 1);
    CHECK_OK(rover_benchmark_reserved(first + count, &r));
    assert_int_equal(r, 0);
    CHECK_OK(rover_benchmark_reserved(first - 1, &r));
    assert_int_equal(r, 0);
    CHECK_OK(rover_benchmark_reserved(0, &r));
    assert_int_equal(r, 0);
    EXPECT_ERROR(rover_benchmark_reserved(0, NULL), ROVER_E_INVALID_ARGUMENT, "out");
}

/* Episode k of stream i is episode (ROVER_BENCHMARK_SEED + i, k), stream by stream. */
static void evaluate_runs_the_reserved_streams(void **state) {
    (void)state;
    rover_model *m = NULL;
    rover_policy *p = NULL;
    CHECK_OK(rover_model_create(&m));
    CHECK_OK(rover_policy_create_threshold(&p, 3));
    enum { E = 3, N = E * ROVER_BENCHMARK_STREAMS };
    double returns[N], one[E];
    rover_summary s, t;
    CHECK_OK(rover_benchmark_evaluate(m, p, N, 2, &s, returns, N));
    assert_true(s.episodes == N);
    for (uint32_t i = 0; i < ROVER_BENCHMARK_STREAMS; i += 33) {
        CHECK_OK(rover_evaluate(m, p, E, ROVER_BENCHMARK_SEED + i, 1, &t, one, E));
        assert_memory_equal(one, returns + i * E, sizeof one);
    }
    CHECK_OK(rover_summarize(returns, N, &t));
    assert_memory_equal(&s, &t, sizeof s);
    rover_summary u;
    CHECK_OK(rover_benchmark_evaluate(m, p, N, 1, &u, NULL, 0));
    assert_memory_equal(&s, &u, sizeof s);
    EXPECT_ERROR(rover_benchmark_evaluate(m, p, N + 1, 1, &u, NULL, 0), ROVER_E_INVALID_ARGUMENT, "multiple");
    EXPECT_ERROR(rover_benchmark_evaluate(m, p, N, 1, &u, returns, N - 1), ROVER_E_INVALID_ARGUMENT, "returns_len");
    EXPECT_ERROR(rover_benchmark_evaluate(m, p, 0, 1, &u, NULL, 0), ROVER_E_INVALID_ARGUMENT, "episodes");
    rover_policy_destroy(p);
    rover_model_destroy(m);
}

/* A truncated environment restarts at the next step with its stream's next episode. */
static void truncate_restarts_at_the_next_step(void **state) {
    (void)state;
    rover_model *m = NULL;
    rover_batch *b = NULL;
    rover_sim *ref = NULL;
    CHECK_OK(rover_model_create(&m));
    CHECK_OK(rover_batch_create(&b, m, NULL, 2, ROVER_BATCH_PRIMITIVE));
    CHECK_OK(rover_sim_create(&ref, m, 0));
    double obs[2 * ROVER_OBS_SIZE], rewards[2], o[ROVER_OBS_SIZE];
    uint8_t term[2];
    const uint8_t mask[2] = {0, 1};
    EXPECT_ERROR(rover_batch_truncate(b, mask, 2), ROVER_E_STATE, "never reset");
    CHECK_OK(rover_batch_reset(b, 40, obs, sizeof obs / sizeof obs[0], NULL, 0));
    const int32_t wait[2] = {ROVER_ACTION_WAIT, ROVER_ACTION_WAIT};
    CHECK_OK(rover_batch_step(b, wait, 2, obs, NULL, rewards, term, NULL));
    CHECK_OK(rover_batch_truncate(b, mask, 2));
    CHECK_OK(rover_batch_step(b, wait, 2, obs, NULL, rewards, term, NULL));
    /* environment 1 restarted: reward 0, the first observation of episode (41, 1) */
    assert_true(rewards[1] == 0.0 && term[1] == 0);
    CHECK_OK(rover_sim_reset(ref, 41, 1));
    CHECK_OK(rover_sim_observe(ref, o, ROVER_OBS_SIZE));
    assert_memory_equal(o, obs + ROVER_OBS_SIZE, sizeof o);
    /* environment 0 went on: two waits of episode (40, 0) */
    double r = 0.0;
    int done = 0;
    CHECK_OK(rover_sim_reset(ref, 40, 0));
    CHECK_OK(rover_sim_step(ref, ROVER_ACTION_WAIT, &r, &done));
    CHECK_OK(rover_sim_step(ref, ROVER_ACTION_WAIT, &r, &done));
    CHECK_OK(rover_sim_observe(ref, o, ROVER_OBS_SIZE));
    assert_memory_equal(o, obs, sizeof o);
    EXPECT_ERROR(rover_batch_truncate(b, mask, 3), ROVER_E_INVALID_ARGUMENT, "batch size");
    EXPECT_ERROR(rover_batch_truncate(b, NULL, 2), ROVER_E_INVALID_ARGUMENT, "mask");
    EXPECT_ERROR(rover_batch_truncate(NULL, mask, 2), ROVER_E_INVALID_ARGUMENT, "batch");
    rover_batch_destroy(b);

    rover_batch_options bo = ROVER_BATCH_OPTIONS_INIT;
    bo.autoreset = ROVER_AUTORESET_SAME_STEP;
    CHECK_OK(rover_batch_create_ext(&b, m, 2, &bo));
    CHECK_OK(rover_batch_reset(b, 40, NULL, 0, NULL, 0));
    EXPECT_ERROR(rover_batch_truncate(b, mask, 2), ROVER_E_STATE, "NEXT_STEP");
    rover_batch_destroy(b);
    rover_sim_destroy(ref);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reserved_seeds),
        cmocka_unit_test(evaluate_runs_the_reserved_streams),
        cmocka_unit_test(truncate_restarts_at_the_next_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
