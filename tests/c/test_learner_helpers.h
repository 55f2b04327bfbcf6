/* Learner helpers shared by the learner suites (test_learners.c,
   test_shaping.c); include after defining ROVER_MDP_EXPERIMENTAL and
   including rover-mdp/experimental.h and test_common.h. */
#ifndef ROVER_TEST_LEARNER_HELPERS_H
#define ROVER_TEST_LEARNER_HELPERS_H

#include <stdlib.h>

/* A learner of the given algorithm and action set, through the options struct. */
static inline rover_learner *make(const rover_model *m, int algorithm, int actions, const rover_abstraction *a,
                                  uint64_t seed, double alpha, double epsilon) {
    rover_learner_options o;
    CHECK_OK(rover_learner_options_init(&o, ROVER_LEARNER_OPTIONS_VERSION));
    o.algorithm = algorithm;
    o.actions = actions;
    o.abstraction = a;
    o.seed = seed;
    o.alpha = alpha;
    o.epsilon = epsilon;
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create_ext(&l, m, &o));
    return l;
}

/* Entries of the learner's Q table: states x actions. */
static inline size_t values_of(const rover_learner *l) {
    size_t s = 0, a = 0;
    CHECK_OK(rover_learner_state_count(l, &s));
    CHECK_OK(rover_learner_action_count(l, &a));
    return s * a;
}

/* A malloc'ed copy of the learner's Q table (the caller frees it). */
static inline double *q_of(const rover_learner *l) {
    size_t n = values_of(l);
    double *q = malloc(n * sizeof *q);
    assert_non_null(q);
    CHECK_OK(rover_learner_q(l, q, n));
    return q;
}

#endif
