/* Fuzz target (d): the solver-policy reader (docs/solver.md, "The
 * solver-policy file").
 *
 * Input: a control byte, then the file's bytes. The control byte's low two
 * bits choose the model the file is loaded with (0 and 3: the defaults, 1:
 * candidate_sites = 2, 2: hidden_difficulty = 1); bit 2 set means "repair
 * the checksum": the header's "fnv1a64" value is replaced by the FNV-1a 64
 * of the payload, so that damage to the values, runs and sizes reaches the
 * checks behind the checksum instead of stopping at it. The file goes to
 * rover_policy_load(), without flags and, on ROVER_E_MISMATCH, with
 * ROVER_LOAD_ALLOW_MODEL_MISMATCH.
 *
 * What loads must be a solver policy whose grid and bound are finite and
 * positive; it acts in a simulator of its model (or is refused with
 * ROVER_E_MISMATCH), is evaluated for two episodes, becomes a learner's
 * potential (the learner runs an episode and its Q stays finite and
 * savable), and is saved, loaded back and saved again (byte-identical). */
#define ROVER_MDP_EXPERIMENTAL
#include "fuzz_common.h"

#include "rover-mdp/experimental.h"

static rover_model *model_of(unsigned which) {
    static rover_model *m[3];
    if (which == 3) which = 0;
    if (!m[which]) {
        FZ_CHECK(FZ_CALL(rover_model_create(&m[which])) == ROVER_OK, "model");
        if (which == 1) FZ_CHECK(FZ_CALL(rover_model_set(m[which], "candidate_sites", 2)) == ROVER_OK, "K");
        if (which == 2) FZ_CHECK(FZ_CALL(rover_model_set(m[which], "hidden_difficulty", 1)) == ROVER_OK, "hidden");
    }
    return m[which];
}

static uint64_t fnv1a64(const uint8_t *p, size_t n) {
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

/* The header's "fnv1a64":"<16 hex digits>" rewritten to the payload's sum. */
static void repair_checksum(uint8_t *data, size_t size) {
    const uint8_t *nl = memchr(data, '\n', size);
    if (!nl) return;
    const size_t header = (size_t)(nl - data);
    static const char key[] = "\"fnv1a64\":\"";
    const size_t klen = sizeof key - 1;
    for (size_t i = 0; i + klen + 16 <= header; ++i) {
        if (memcmp(data + i, key, klen) != 0) continue;
        char hex[17];
        snprintf(hex, sizeof hex, "%016llx", (unsigned long long)fnv1a64(nl + 1, size - header - 1));
        memcpy(data + i + klen, hex, 16);
        return;
    }
}

static void exercise(rover_policy *p, rover_model *m) {
    int kind = -1, set = -1;
    FZ_CHECK(FZ_CALL(rover_policy_kind_get(p, &kind)) == ROVER_OK && kind == ROVER_POLICY_SOLVER,
             "a solver-policy file loaded as kind %d", kind);
    FZ_CHECK(FZ_CALL(rover_policy_action_set(p, &set)) == ROVER_OK &&
                 (set == ROVER_SOLVER_MACRO || set == ROVER_SOLVER_PRIMITIVE),
             "action set %d", set);
    double steps[2] = {0, 0}, upper = NAN;
    uint32_t dims[4] = {0, 0, 0, 0};
    FZ_CHECK(FZ_CALL(rover_policy_solver_grid(p, steps, dims, &upper)) == ROVER_OK, "grid");
    FZ_CHECK(isfinite(steps[0]) && steps[0] > 0 && isfinite(steps[1]) && steps[1] > 0, "steps %g %g", steps[0], steps[1]);
    FZ_CHECK(dims[0] >= 1 && dims[1] >= 1 && dims[2] >= 1 && dims[3] >= 30 && isfinite(upper), "dims or bound");

    /* A variant's policy acts only in its own model; the base model's file
     * loaded with a variant model (allowed mismatch) is refused at use. */
    rover_sim *sim = NULL;
    FZ_CHECK(FZ_CALL(rover_sim_create(&sim, m, 11)) == ROVER_OK, "sim");
    int act = -1;
    int rc = FZ_CALL(rover_policy_act(p, sim, &act));
    FZ_CHECK(rc == ROVER_E_MISMATCH || (rc == ROVER_OK && act >= ROVER_ACTION_LEAVE && act <= ROVER_ACTION_WAIT),
             "act: %s, action %d", rover_status_name(rc), act);
    const int fits = rc == ROVER_OK;
    rover_summary s;
    rc = FZ_CALL(rover_evaluate(m, p, 2, 5, 1, &s, NULL, 0));
    FZ_CHECK(rc == ROVER_E_MISMATCH || (rc == ROVER_OK && isfinite(s.mean)), "evaluate: %s", rover_status_name(rc));
    FZ_CHECK((rc == ROVER_OK) == fits, "act and evaluate disagree on whether the policy fits");

    /* The potential of a learner of its action set: one episode, then Q is
     * finite and the learner saves (the file would otherwise hold null). */
    rover_learner_options lo;
    FZ_CHECK(FZ_CALL(rover_learner_options_init(&lo, ROVER_LEARNER_OPTIONS_VERSION)) == ROVER_OK, "options");
    lo.actions = set == ROVER_SOLVER_PRIMITIVE ? ROVER_ACTIONS_PRIMITIVE : ROVER_ACTIONS_MACRO;
    rover_learner *l = NULL;
    FZ_CHECK(FZ_CALL(rover_learner_create_ext(&l, m, &lo)) == ROVER_OK, "learner");
    rc = FZ_CALL(rover_learner_set_potential(l, p));
    FZ_CHECK(rc == ROVER_OK || rc == ROVER_E_MISMATCH, "set_potential: %s", rover_status_name(rc));
    if (rc == ROVER_OK) {
        rover_sim *start = NULL;
        double phi = NAN;
        FZ_CHECK(FZ_CALL(rover_sim_create(&start, m, 3)) == ROVER_OK, "sim");
        FZ_CHECK(FZ_CALL(rover_learner_potential(l, start, &phi)) == ROVER_OK && isfinite(phi),
                 "the potential of the start state is %g", phi);
        rover_sim_destroy(start);
        FZ_CHECK(FZ_CALL(rover_learner_run(l, 1)) == ROVER_OK, "a shaped episode: %s", rover_last_error());
        size_t states = 0;
        FZ_CHECK(FZ_CALL(rover_learner_state_count(l, &states)) == ROVER_OK, "states");
        const size_t n = (lo.actions == ROVER_ACTIONS_PRIMITIVE ? 4 : 2) * states;
        double *q = (double *)malloc(n * sizeof *q);
        FZ_CHECK(q && FZ_CALL(rover_learner_q(l, q, n)) == ROVER_OK, "q: %s", rover_last_error());
        for (size_t i = 0; i < n; ++i) FZ_CHECK(isfinite(q[i]), "q[%zu] = %g after a shaped episode", i, q[i]);
        free(q);
        const char *lf = fz_path(2, "shaped-learner.json");
        FZ_CHECK(FZ_CALL(rover_learner_save(l, lf)) == ROVER_OK, "saving the shaped learner: %s", rover_last_error());
        rover_learner *back = NULL;
        FZ_CHECK(FZ_CALL(rover_learner_load(&back, m, lf, 0)) == ROVER_OK, "reloading it: %s", rover_last_error());
        rover_learner_destroy(back);
        unlink(lf);
    }
    rover_learner_destroy(l);
    rover_sim_destroy(sim);

    const char *f1 = fz_path(0, "solver1.pol"), *f2 = fz_path(1, "solver2.pol");
    FZ_CHECK(FZ_CALL(rover_policy_save(p, m, f1)) == ROVER_OK, "save: %s", rover_last_error());
    rover_policy *q = NULL;
    FZ_CHECK(FZ_CALL(rover_policy_load(&q, m, f1, ROVER_LOAD_ALLOW_MODEL_MISMATCH)) == ROVER_OK, "reload: %s",
             rover_last_error());
    double steps2[2], upper2 = NAN;
    uint32_t dims2[4];
    FZ_CHECK(FZ_CALL(rover_policy_solver_grid(q, steps2, dims2, &upper2)) == ROVER_OK, "grid again");
    FZ_CHECK(memcmp(steps, steps2, sizeof steps) == 0 && memcmp(dims, dims2, sizeof dims) == 0 &&
                 fz_same_double(upper, upper2),
             "the grid changed in a round trip");
    FZ_CHECK(FZ_CALL(rover_policy_save(q, m, f2)) == ROVER_OK, "save again");
    FZ_CHECK(fz_same_file(f1, f2), "saving a reloaded solver policy gives another file");
    rover_policy_destroy(q);
    unlink(f1);
    unlink(f2);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static char sentinel;
    if (size < 1) return 0;
    const unsigned control = data[0];
    size_t n = size - 1;
    uint8_t *file = (uint8_t *)malloc(n ? n : 1);
    if (n) memcpy(file, data + 1, n);
    if (control & 4) repair_checksum(file, n);
    char path[600];
    int fd = fz_bytes_to_path(file, n, path, sizeof path);
    free(file);
    rover_model *m = model_of(control & 3);

    for (uint32_t flags = 0; flags <= ROVER_LOAD_ALLOW_MODEL_MISMATCH; ++flags) {
        rover_policy *p = (rover_policy *)&sentinel;
        int rc = FZ_CALL(rover_policy_load(&p, m, path, flags));
        if (rc != ROVER_OK) {
            FZ_CHECK(p == (rover_policy *)&sentinel, "policy out written on failure");
            FZ_CHECK(rc == ROVER_E_PARSE || rc == ROVER_E_MISMATCH || rc == ROVER_E_LIMIT || rc == ROVER_E_IO,
                     "solver-policy load: unexpected %s", rover_status_name(rc));
            if (rc == ROVER_E_MISMATCH) continue;
            break;
        }
        int kind = -1;
        FZ_CHECK(FZ_CALL(rover_policy_kind_get(p, &kind)) == ROVER_OK, "kind");
        /* Policy and learner files are fuzz_files' inputs; only solver policies are exercised here. */
        if (kind == ROVER_POLICY_SOLVER) exercise(p, m);
        rover_policy_destroy(p);
        break;
    }
    if (fd >= 0) close(fd);
    return 0;
}
