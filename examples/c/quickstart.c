/*
 * quickstart.c: evaluate threshold policies on the default rover model.
 *
 *   cc quickstart.c $(pkg-config --cflags --libs rover-mdp) -o quickstart
 *   ./quickstart [episodes [seed]]
 *
 * For each threshold 0..10 ("investigate a site iff its importance is at
 * least the threshold") it prints the mean return over the episodes with its
 * 95% confidence interval. Every call's status is checked: on failure the
 * program prints the library's message and exits with status 1.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

#include <rover-mdp/rover.h>

/* Reports a failed call; returns 1 if it failed, so that callers can write
   `if (failed(status, "what")) goto done;`. */
static int failed(int status, const char *what)
{
    if (status == ROVER_OK) {
        return 0;
    }
    fprintf(stderr, "quickstart: %s failed: %s (%s)\n", what, rover_status_name(status), rover_last_error());
    return 1;
}

static int parse_u64(const char *text, uint64_t *out)
{
    char *end = NULL;
    unsigned long long value;
    errno = 0;
    value = strtoull(text, &end, 10);
    if (errno != 0 || end == text || *end != '\0' || text[0] == '-') {
        return 0;
    }
    *out = (uint64_t)value;
    return 1;
}

int main(int argc, char **argv)
{
    uint64_t episodes = 2000;
    uint64_t seed = 1;
    rover_model *model = NULL;
    int threshold;
    int exit_code = 1;

    if (argc > 3 || (argc > 1 && !parse_u64(argv[1], &episodes)) || (argc > 2 && !parse_u64(argv[2], &seed))) {
        fprintf(stderr, "usage: %s [episodes [seed]]\n", argv[0]);
        return 2;
    }

    /* The headers this program was compiled with must match the library
       that the dynamic loader found. */
    if (failed(ROVER_CHECK_VERSION(), "rover_check_version")) {
        return 1;
    }
    printf("rover-mdp %s (ABI %u), %llu episodes, seed %llu\n", rover_version_string(),
           (unsigned)rover_abi_version(), (unsigned long long)episodes, (unsigned long long)seed);

    if (failed(rover_model_create(&model), "rover_model_create")) {
        return 1;
    }

    printf("threshold  mean return   95%% CI\n");
    for (threshold = 0; threshold <= 10; ++threshold) {
        rover_policy *policy = NULL;
        rover_summary summary;
        double low, high;
        int status;

        if (failed(rover_policy_create_threshold(&policy, threshold), "rover_policy_create_threshold")) {
            goto done;
        }
        /* threads = 0: one per core; the result does not depend on it. */
        status = rover_evaluate(model, policy, episodes, seed, 0, &summary, NULL, 0);
        rover_policy_destroy(policy);
        if (failed(status, "rover_evaluate")) {
            goto done;
        }
        if (summary.episodes >= 2) {
            if (failed(rover_mean_ci(&summary, 0.95, &low, &high), "rover_mean_ci")) {
                goto done;
            }
            printf("%9d  %11.4f   [%.4f, %.4f]\n", threshold, summary.mean, low, high);
        } else {
            printf("%9d  %11.4f\n", threshold, summary.mean);
        }
    }
    exit_code = 0;

done:
    rover_model_destroy(model);
    return exit_code;
}
