/* Threaded stress test of the documented thread-safety rules (label "threads",
 * run under ThreadSanitizer by scripts/sanitize.sh).
 *
 * One model, one abstraction and threshold, tabular and callback policies are
 * shared by THREADS threads. Each thread, ROUNDS times: reads the model
 * (get, to_json, fingerprint), creates its own simulator and runs a fixed
 * action script, evaluates every shared policy (single-threaded and with the
 * library's own worker threads, nested), creates a learner from the shared
 * model and abstraction and runs it, steps a batch, saves the model to one
 * path shared by all threads and loads it back, and provokes an error
 * whose message must be its own (rover_last_error() is per thread). Every
 * result must be bit-identical to the one computed first on one thread.
 * Prints "N passed, N failed". */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rover-mdp/rover.h"

#ifndef STRESS_THREADS
#define STRESS_THREADS 4
#endif
#define ROUNDS 3
#define EPISODES 600
#define LEARN_EPISODES 200

static rover_model *model;
static char shared_path[300]; /* every thread saves to and loads from this one file */
static rover_abstraction *abstraction;
static rover_policy *policies[3];
static const char *policy_names[3] = {"threshold", "tabular", "callback"};

typedef struct {
    rover_summary eval[3];
    double sim_total;
    uint64_t sim_steps;
    double *q;
    size_t qlen;
    double batch_returns[4];
    uint64_t fingerprint;
    char *json;
} results;

static results reference;

static int callback(const double *obs, size_t len, size_t s, void *user) {
    (void)len;
    (void)s;
    (void)user;
    return obs[ROVER_OBS_IMPORTANCE] >= 4 && obs[ROVER_OBS_TIME] > 2.0;
}

static int same(const void *a, const void *b, size_t n) { return memcmp(a, b, n) == 0; }

#define TRY(expr)                                                                              \
    do {                                                                                       \
        int rc_ = (expr);                                                                      \
        if (rc_ != ROVER_OK) {                                                                 \
            fprintf(stderr, "%s:%d: %s: %s\n", __FILE__, __LINE__, #expr, rover_last_error()); \
            return -1;                                                                         \
        }                                                                                      \
    } while (0)

/* Everything one thread computes in one round. */
static int compute(results *r, uint32_t eval_threads, int id) {
    TRY(rover_model_fingerprint(model, &r->fingerprint));
    size_t need = 0;
    TRY(rover_model_to_json(model, NULL, 0, &need));
    r->json = malloc(need);
    TRY(rover_model_to_json(model, r->json, need, NULL));
    double v;
    TRY(rover_model_get(model, "day_length", &v));

    rover_sim *sim;
    TRY(rover_sim_create(&sim, model, 99));
    int done = 0, k = 0;
    while (!done) {
        TRY(rover_sim_step(sim, (k++ * 7) % ROVER_ACTION_COUNT, NULL, &done));
    }
    TRY(rover_sim_total_reward(sim, &r->sim_total));
    TRY(rover_sim_step_count(sim, &r->sim_steps));
    rover_sim_destroy(sim);

    for (int p = 0; p < 3; ++p) {
        TRY(rover_evaluate(model, policies[p], EPISODES, 2024, eval_threads, &r->eval[p], NULL, 0));
    }

    rover_learner *l;
    TRY(rover_learner_create(&l, model, abstraction, 5));
    TRY(rover_learner_run(l, LEARN_EPISODES / 2));
    TRY(rover_learner_run(l, LEARN_EPISODES / 2));
    size_t states;
    TRY(rover_learner_state_count(l, &states));
    r->qlen = 2 * states;
    r->q = malloc(r->qlen * sizeof *r->q);
    TRY(rover_learner_q(l, r->q, r->qlen));
    rover_learner_destroy(l);

    rover_batch *b;
    TRY(rover_batch_create(&b, model, abstraction, 4, ROVER_BATCH_CHOICE));
    TRY(rover_batch_reset(b, 77, NULL, 0, NULL, 0));
    int32_t actions[4] = {0, 1, 1, 0};
    for (int step = 0; step < 50; ++step) {
        TRY(rover_batch_step(b, actions, 4, NULL, NULL, NULL, NULL, r->batch_returns));
    }
    rover_batch_destroy(b);

    /* Concurrent saves to one path: each is complete, whichever wins. */
    for (int k = 0; k < 5; ++k) {
        TRY(rover_model_save(model, shared_path));
        rover_model *back;
        TRY(rover_model_create_from_file(&back, shared_path));
        uint64_t fp = 0;
        TRY(rover_model_fingerprint(back, &fp));
        rover_model_destroy(back);
        if (fp != r->fingerprint) return -3;
    }

    /* Per-thread error message. */
    char name[64];
    snprintf(name, sizeof name, "no_such_parameter_of_thread_%d", id);
    if (rover_model_get(model, name, &v) == ROVER_OK) return -1;
    if (!strstr(rover_last_error(), name)) {
        fprintf(stderr, "thread %d sees another thread's message: %s\n", id, rover_last_error());
        return -2;
    }
    return 0;
}

static void free_results(results *r) {
    free(r->q);
    free(r->json);
    r->q = NULL;
    r->json = NULL;
}

typedef struct {
    int id;
    int passed, failed;
} worker_arg;

static void *worker(void *p) {
    worker_arg *a = p;
    for (int round = 0; round < ROUNDS; ++round) {
        results r;
        memset(&r, 0, sizeof r);
        uint32_t eval_threads = (uint32_t)((a->id + round) % 3); /* 0 (one per core), 1, 2 */
        int rc = compute(&r, eval_threads, a->id);
        int ok = rc == 0;
        if (ok) {
            for (int k = 0; k < 3; ++k) {
                if (!same(&r.eval[k], &reference.eval[k], sizeof r.eval[k])) {
                    fprintf(stderr, "thread %d round %d: %s evaluation differs (threads %u)\n", a->id, round,
                            policy_names[k], eval_threads);
                    ok = 0;
                }
            }
            if (r.sim_total != reference.sim_total || r.sim_steps != reference.sim_steps) ok = 0;
            if (r.qlen != reference.qlen || !same(r.q, reference.q, r.qlen * sizeof *r.q)) ok = 0;
            if (!same(r.batch_returns, reference.batch_returns, sizeof r.batch_returns)) ok = 0;
            if (r.fingerprint != reference.fingerprint || strcmp(r.json, reference.json) != 0) ok = 0;
            if (!ok) fprintf(stderr, "thread %d round %d: results differ from the single-threaded ones\n", a->id, round);
        }
        if (ok) ++a->passed;
        else ++a->failed;
        free_results(&r);
    }
    return NULL;
}

int main(void) {
    static char dir[256];
    const char *base = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/rover-stress-XXXXXX", base && base[0] ? base : "/tmp");
    if (!mkdtemp(dir)) return 1;
    snprintf(shared_path, sizeof shared_path, "%s/shared.json", dir);
    if (rover_model_create(&model) != ROVER_OK || rover_model_set(model, "storage_capacity", 3) != ROVER_OK ||
        rover_abstraction_create(&abstraction, model, 6, 2, 2, 3) != ROVER_OK ||
        rover_policy_create_threshold(&policies[0], 5) != ROVER_OK ||
        rover_policy_create_callback(&policies[2], abstraction, callback, NULL) != ROVER_OK) {
        fprintf(stderr, "setup: %s\n", rover_last_error());
        return 1;
    }
    size_t states = 0;
    rover_abstraction_state_count(abstraction, &states);
    int32_t *table = malloc(states * sizeof *table);
    for (size_t i = 0; i < states; ++i) table[i] = (int32_t)(i % 10 >= 3 + (i / 60) % 4);
    if (rover_policy_create_tabular(&policies[1], abstraction, table, states) != ROVER_OK) return 1;
    free(table);

    if (compute(&reference, 1, -1) != 0) {
        fprintf(stderr, "reference run failed\n");
        return 1;
    }

    pthread_t threads[STRESS_THREADS];
    worker_arg args[STRESS_THREADS];
    for (int i = 0; i < STRESS_THREADS; ++i) {
        args[i] = (worker_arg){i, 0, 0};
        if (pthread_create(&threads[i], NULL, worker, &args[i]) != 0) return 1;
    }
    int passed = 0, failed = 0;
    for (int i = 0; i < STRESS_THREADS; ++i) {
        pthread_join(threads[i], NULL);
        passed += args[i].passed;
        failed += args[i].failed;
    }
    free_results(&reference);
    unlink(shared_path);
    if (rmdir(dir) != 0) {
        fprintf(stderr, "temporary files left in %s\n", dir);
        ++failed;
    }
    for (int p = 0; p < 3; ++p) rover_policy_destroy(policies[p]);
    rover_abstraction_destroy(abstraction);
    rover_model_destroy(model);
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
