/* Times rover_evaluate() from C, for comparison with the same call made
 * through the Python binding (tests/python/bench_python.py).
 *
 *   rover-mdp-bench-evaluate EPISODES THRESHOLD THREADS REPEATS [SEED]
 *
 * Prints one line per repetition: "seconds mean". A returns buffer is
 * passed, as the Python binding does with returns=True. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "rover-mdp/rover.h"

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int fail(const char *what, int rc) {
    fprintf(stderr, "%s: %s: %s\n", what, rover_status_name(rc), rover_last_error());
    return 1;
}

int main(int argc, char **argv) {
    if (argc < 5) {
        fprintf(stderr, "usage: %s EPISODES THRESHOLD THREADS REPEATS [SEED]\n", argv[0]);
        return 2;
    }
    unsigned long long episodes = strtoull(argv[1], NULL, 10);
    int threshold = atoi(argv[2]);
    unsigned threads = (unsigned)strtoul(argv[3], NULL, 10);
    int repeats = atoi(argv[4]);
    unsigned long long seed = argc > 5 ? strtoull(argv[5], NULL, 10) : 1;
    int rc = ROVER_CHECK_VERSION();
    if (rc != ROVER_OK) return fail("rover_check_version", rc);

    rover_model *model = NULL;
    rover_policy *policy = NULL;
    if ((rc = rover_model_create(&model)) != ROVER_OK) return fail("rover_model_create", rc);
    if ((rc = rover_policy_create_threshold(&policy, threshold)) != ROVER_OK) return fail("rover_policy_create_threshold", rc);
    double *returns = malloc(sizeof(double) * (size_t)episodes);
    if (!returns) return fail("malloc", ROVER_E_NO_MEMORY);

    for (int r = 0; r < repeats; ++r) {
        rover_summary s;
        double t0 = now();
        rc = rover_evaluate(model, policy, episodes, seed, threads, &s, returns, (size_t)episodes);
        double t1 = now();
        if (rc != ROVER_OK) return fail("rover_evaluate", rc);
        printf("%.6f %.17g\n", t1 - t0, s.mean);
        fflush(stdout);
    }
    free(returns);
    rover_policy_destroy(policy);
    rover_model_destroy(model);
    return 0;
}
