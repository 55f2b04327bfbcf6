/* Fuzz target (b): the policy and learner loaders.
 *
 * The input bytes are a file (a memfd reached through /proc/self/fd). It is
 * given to rover_policy_load() and rover_learner_load() with the default
 * model, first without flags and, on ROVER_E_MISMATCH, with
 * ROVER_LOAD_ALLOW_MODEL_MISMATCH. What loads is exercised: a policy is
 * queried, evaluated for a few episodes, saved, loaded back and saved again
 * (the two saves must be byte-identical and the policies equal); a learner
 * is saved, loaded back (Q, visits, episodes and settings must be equal),
 * saved again (byte-identical), loaded as a policy (its greedy table), run
 * for one more episode and evaluated. */
#include "fuzz_common.h"

static rover_model *default_model(void) {
    static rover_model *m;
    if (!m) FZ_CHECK(FZ_CALL(rover_model_create(&m)) == ROVER_OK, "model");
    return m;
}

static int32_t *table_of(const rover_policy *p, size_t *n) {
    *n = 0;
    int kind = -1;
    FZ_CHECK(FZ_CALL(rover_policy_kind_get(p, &kind)) == ROVER_OK, "kind");
    if (kind != ROVER_POLICY_TABULAR) return NULL;
    size_t states = 0;
    FZ_CHECK(FZ_CALL(rover_policy_state_count(p, &states)) == ROVER_OK, "state count");
    FZ_CHECK(states >= ROVER_IMPORTANCE_LEVELS && states <= ROVER_MAX_ABSTRACT_STATES && states % 10 == 0,
             "state count %zu", states);
    int32_t *t = (int32_t *)malloc(states * sizeof *t);
    if (states > 1) FZ_CHECK(FZ_CALL(rover_policy_table(p, t, states - 1)) == ROVER_E_INVALID_ARGUMENT, "short table");
    FZ_CHECK(FZ_CALL(rover_policy_table(p, t, states)) == ROVER_OK, "table");
    for (size_t i = 0; i < states; ++i) FZ_CHECK(t[i] == 0 || t[i] == 1, "table[%zu] = %d", i, t[i]);
    *n = states;
    return t;
}

static void same_policy(const rover_policy *a, const rover_policy *b) {
    int ka = -1, kb = -2;
    FZ_CHECK(FZ_CALL(rover_policy_kind_get(a, &ka)) == ROVER_OK && FZ_CALL(rover_policy_kind_get(b, &kb)) == ROVER_OK,
             "kind");
    FZ_CHECK(ka == kb, "kinds %d and %d", ka, kb);
    size_t na = 0, nb = 0;
    int32_t *ta = table_of(a, &na), *tb = table_of(b, &nb);
    FZ_CHECK(na == nb && (na == 0 || memcmp(ta, tb, na * sizeof *ta) == 0), "tables differ");
    free(ta);
    free(tb);
    int32_t tha[ROVER_MAX_BINS], thb[ROVER_MAX_BINS];
    size_t bins_a = 0, bins_b = 0;
    FZ_CHECK(FZ_CALL(rover_policy_thresholds(a, tha, ROVER_MAX_BINS, &bins_a)) == ROVER_OK, "thresholds");
    FZ_CHECK(FZ_CALL(rover_policy_thresholds(b, thb, ROVER_MAX_BINS, &bins_b)) == ROVER_OK, "thresholds");
    FZ_CHECK(bins_a == bins_b && memcmp(tha, thb, bins_a * sizeof tha[0]) == 0, "thresholds differ");
    for (size_t i = 0; i < bins_a; ++i) FZ_CHECK(tha[i] >= 0 && tha[i] <= 10, "threshold %d", tha[i]);
}

static void evaluate_briefly(const rover_policy *p, uint64_t episodes) {
    rover_summary s;
    double returns[4];
    int rc = FZ_CALL(rover_evaluate(default_model(), p, episodes, 7, 1, &s, returns, 4));
    FZ_CHECK(rc == ROVER_OK, "evaluating a loaded policy failed: %s", rover_last_error());
    FZ_CHECK(s.episodes == episodes && isfinite(s.mean) && s.min <= s.max && s.min >= 0.0, "summary");
    for (uint64_t i = 0; i < episodes; ++i) FZ_CHECK(returns[i] >= s.min && returns[i] <= s.max, "return %g", returns[i]);
}

static void exercise_policy(rover_policy *p) {
    const char *f1 = fz_path(0, "policy1.json"), *f2 = fz_path(1, "policy2.json");
    int kind = -1;
    FZ_CHECK(FZ_CALL(rover_policy_kind_get(p, &kind)) == ROVER_OK, "kind");
    FZ_CHECK(kind == ROVER_POLICY_THRESHOLD || kind == ROVER_POLICY_TABULAR, "a loaded policy of kind %d", kind);
    rover_abstraction *a = NULL;
    int rc = FZ_CALL(rover_policy_abstraction(p, &a));
    FZ_CHECK((rc == ROVER_OK) == (kind == ROVER_POLICY_TABULAR), "abstraction of kind %d: %d", kind, rc);
    if (a) {
        rover_sim *sim = NULL;
        FZ_CHECK(FZ_CALL(rover_sim_create(&sim, default_model(), 3)) == ROVER_OK, "sim");
        size_t idx = 0, states = 0;
        FZ_CHECK(FZ_CALL(rover_abstraction_index_sim(a, sim, &idx)) == ROVER_OK, "index_sim: %s", rover_last_error());
        FZ_CHECK(FZ_CALL(rover_abstraction_state_count(a, &states)) == ROVER_OK && idx < states, "index");
        int choice = -1;
        FZ_CHECK(FZ_CALL(rover_policy_choose(p, sim, &choice)) == ROVER_OK && (choice == 0 || choice == 1), "choose");
        rover_sim_destroy(sim);
        rover_abstraction_destroy(a);
    }
    evaluate_briefly(p, 3);

    FZ_CHECK(FZ_CALL(rover_policy_save(p, default_model(), f1)) == ROVER_OK, "save: %s", rover_last_error());
    rover_policy *q = NULL;
    FZ_CHECK(FZ_CALL(rover_policy_load(&q, default_model(), f1, 0)) == ROVER_OK, "reload: %s", rover_last_error());
    same_policy(p, q);
    FZ_CHECK(FZ_CALL(rover_policy_save(q, default_model(), f2)) == ROVER_OK, "save again");
    FZ_CHECK(fz_same_file(f1, f2), "saving a reloaded policy gives another file");
    rover_policy_destroy(q);
    unlink(f1);
    unlink(f2);
}

typedef struct {
    uint64_t episodes;
    size_t states;
    double *q;
    uint64_t *visits;
    double alpha, epsilon, initial_q;
} learner_view;

static learner_view view_of(const rover_learner *l) {
    learner_view v;
    FZ_CHECK(FZ_CALL(rover_learner_episodes(l, &v.episodes)) == ROVER_OK, "episodes");
    FZ_CHECK(FZ_CALL(rover_learner_state_count(l, &v.states)) == ROVER_OK, "states");
    FZ_CHECK(v.states >= 10 && v.states <= ROVER_MAX_ABSTRACT_STATES, "states %zu", v.states);
    v.q = (double *)malloc(2 * v.states * sizeof *v.q);
    v.visits = (uint64_t *)malloc(2 * v.states * sizeof *v.visits);
    FZ_CHECK(FZ_CALL(rover_learner_q(l, v.q, 2 * v.states)) == ROVER_OK, "q");
    FZ_CHECK(FZ_CALL(rover_learner_visits(l, v.visits, 2 * v.states)) == ROVER_OK, "visits");
    FZ_CHECK(FZ_CALL(rover_learner_q(l, v.q, 2 * v.states - 1)) == ROVER_E_INVALID_ARGUMENT, "short q");
    FZ_CHECK(FZ_CALL(rover_learner_get(l, "alpha", &v.alpha)) == ROVER_OK, "alpha");
    FZ_CHECK(FZ_CALL(rover_learner_get(l, "epsilon", &v.epsilon)) == ROVER_OK, "epsilon");
    FZ_CHECK(FZ_CALL(rover_learner_get(l, "initial_q", &v.initial_q)) == ROVER_OK, "initial_q");
    FZ_CHECK(v.alpha > 0 && v.alpha <= 1 && v.epsilon >= 0 && v.epsilon <= 1 && isfinite(v.initial_q), "settings");
    for (size_t i = 0; i < 2 * v.states; ++i) FZ_CHECK(isfinite(v.q[i]), "q[%zu] = %g", i, v.q[i]);
    return v;
}

static void same_view(const learner_view *a, const learner_view *b) {
    FZ_CHECK(a->episodes == b->episodes && a->states == b->states, "episodes / states differ");
    FZ_CHECK(memcmp(a->q, b->q, 2 * a->states * sizeof *a->q) == 0, "Q differs after a round trip");
    FZ_CHECK(memcmp(a->visits, b->visits, 2 * a->states * sizeof *a->visits) == 0, "visits differ");
    FZ_CHECK(fz_same_double(a->alpha, b->alpha) && fz_same_double(a->epsilon, b->epsilon) &&
                 fz_same_double(a->initial_q, b->initial_q),
             "settings differ");
}

static void free_view(learner_view *v) {
    free(v->q);
    free(v->visits);
}

static void exercise_learner(rover_learner *l) {
    const char *f1 = fz_path(2, "learner1.json"), *f2 = fz_path(3, "learner2.json");
    learner_view v = view_of(l);

    FZ_CHECK(FZ_CALL(rover_learner_save(l, f1)) == ROVER_OK, "save: %s", rover_last_error());
    rover_learner *l2 = NULL;
    FZ_CHECK(FZ_CALL(rover_learner_load(&l2, default_model(), f1, 0)) == ROVER_OK, "reload: %s", rover_last_error());
    learner_view v2 = view_of(l2);
    same_view(&v, &v2);
    FZ_CHECK(FZ_CALL(rover_learner_save(l2, f2)) == ROVER_OK, "save again");
    FZ_CHECK(fz_same_file(f1, f2), "saving a reloaded learner gives another file");

    /* A learner file is also a policy file: its greedy policy. */
    rover_policy *greedy = NULL, *as_file = NULL;
    FZ_CHECK(FZ_CALL(rover_learner_policy(l, &greedy)) == ROVER_OK, "greedy");
    FZ_CHECK(FZ_CALL(rover_policy_load(&as_file, default_model(), f1, 0)) == ROVER_OK, "learner file as policy: %s",
             rover_last_error());
    same_policy(greedy, as_file);
    evaluate_briefly(greedy, 2);
    rover_policy_destroy(greedy);
    rover_policy_destroy(as_file);

    /* One more episode: the count must advance by exactly one, or the run
     * must be refused (it must never wrap around). */
    int rc = FZ_CALL(rover_learner_run(l2, 1));
    uint64_t after = 0;
    FZ_CHECK(FZ_CALL(rover_learner_episodes(l2, &after)) == ROVER_OK, "episodes");
    if (rc == ROVER_OK) {
        FZ_CHECK(v.episodes < UINT64_MAX && after == v.episodes + 1, "episode count %llu after one run from %llu",
                 (unsigned long long)after, (unsigned long long)v.episodes);
    } else {
        FZ_CHECK(rc == ROVER_E_LIMIT || rc == ROVER_E_INVALID_ARGUMENT, "run: %s", rover_status_name(rc));
        FZ_CHECK(after == v.episodes, "a refused run changed the episode count");
    }

    free_view(&v);
    free_view(&v2);
    rover_learner_destroy(l2);
    unlink(f1);
    unlink(f2);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static char sentinel;
    char path[600];
    int fd = fz_bytes_to_path(data, size, path, sizeof path);
    rover_model *m = default_model();

    for (uint32_t flags = 0; flags <= ROVER_LOAD_ALLOW_MODEL_MISMATCH; ++flags) {
        rover_policy *p = (rover_policy *)&sentinel;
        int rc = FZ_CALL(rover_policy_load(&p, m, path, flags));
        if (rc != ROVER_OK) {
            FZ_CHECK(p == (rover_policy *)&sentinel, "policy out written on failure");
            FZ_CHECK(rc == ROVER_E_PARSE || rc == ROVER_E_MISMATCH || rc == ROVER_E_LIMIT || rc == ROVER_E_IO,
                     "policy load: unexpected %s", rover_status_name(rc));
            FZ_CHECK(!(flags && rc == ROVER_E_MISMATCH && strstr(rover_last_error(), "fingerprint")),
                     "a fingerprint mismatch refused although allowed");
            if (rc == ROVER_E_MISMATCH) continue;
            break;
        }
        if (flags) FZ_CHECK(strstr(rover_last_error(), "warning") != NULL, "an allowed mismatch left no warning");
        exercise_policy(p);
        rover_policy_destroy(p);
        break;
    }

    for (uint32_t flags = 0; flags <= ROVER_LOAD_ALLOW_MODEL_MISMATCH; ++flags) {
        rover_learner *l = (rover_learner *)&sentinel;
        int rc = FZ_CALL(rover_learner_load(&l, m, path, flags));
        if (rc != ROVER_OK) {
            FZ_CHECK(l == (rover_learner *)&sentinel, "learner out written on failure");
            FZ_CHECK(rc == ROVER_E_PARSE || rc == ROVER_E_MISMATCH || rc == ROVER_E_LIMIT || rc == ROVER_E_IO,
                     "learner load: unexpected %s", rover_status_name(rc));
            if (rc == ROVER_E_MISMATCH) continue;
            break;
        }
        exercise_learner(l);
        rover_learner_destroy(l);
        break;
    }

    if (fd >= 0) close(fd);
    return 0;
}
