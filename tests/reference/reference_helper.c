/* The library's side of the reference comparison, through the public C API.
 *
 *   rover_reference_helper params [PARAMS.json]
 *       prints rover_model_to_json() of the defaults (or of the file)
 *   rover_reference_helper returns THRESHOLD EPISODES SEED [PARAMS.json]
 *       prints the return of each episode (seed, 0..EPISODES-1) of the
 *       threshold policy, one per line in C99 hexadecimal (%a, exact)
 *   rover_reference_helper summary THRESHOLD EPISODES SEED [PARAMS.json]
 *       prints episodes, mean, sd and se of rover_evaluate()
 *   rover_reference_helper trace THRESHOLD EPISODES SEED [PARAMS.json]
 *       runs the episodes through rover_sim_reset/observe/decide and prints,
 *       per episode, the return, the step count and the time and battery at
 *       every decision and at the end (%a): the continuous state, not only
 *       the (discrete) returns, must match the reference bit for bit
 *   rover_reference_helper choose THRESHOLD EPISODES SEED [PARAMS.json]
 *       the model variants through the experimental calls: per episode, at
 *       every decision the time, battery, observed difficulty, importance
 *       and (hidden difficulty) the belief; the threshold decides whether to
 *       investigate; with candidate_sites > 1 the rover departs, reads the
 *       candidates and drives to the one with the shortest traversal (not
 *       the default candidate); one line per episode of space-separated
 *       tokens, doubles in %a
 */
#define ROVER_MDP_EXPERIMENTAL
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rover-mdp/experimental.h"
#include "rover-mdp/rover.h"

static int die(const char *what, int rc) {
    fprintf(stderr, "rover_reference_helper: %s failed: %s (%s)\n", what, rover_status_name(rc), rover_last_error());
    return 1;
}

static int usage(void) {
    fprintf(stderr,
            "usage: rover_reference_helper params [PARAMS.json]\n"
            "       rover_reference_helper returns THRESHOLD EPISODES SEED [PARAMS.json]\n"
            "       rover_reference_helper summary THRESHOLD EPISODES SEED [PARAMS.json]\n"
            "       rover_reference_helper trace THRESHOLD EPISODES SEED [PARAMS.json]\n"
            "       rover_reference_helper choose THRESHOLD EPISODES SEED [PARAMS.json]\n");
    return 2;
}

static int make_model(rover_model **m, const char *path) {
    int rc = path ? rover_model_create_from_file(m, path) : rover_model_create(m);
    return rc;
}

int main(int argc, char **argv) {
    if (argc < 2) return usage();
    const char *cmd = argv[1];
    rover_model *model = NULL;
    int rc;

    if (strcmp(cmd, "params") == 0) {
        if (argc > 3) return usage();
        if ((rc = make_model(&model, argc == 3 ? argv[2] : NULL)) != ROVER_OK) return die("model", rc);
        size_t need = 0;
        if ((rc = rover_model_to_json(model, NULL, 0, &need)) != ROVER_OK) return die("rover_model_to_json", rc);
        char *buf = malloc(need);
        if (!buf) return 1;
        if ((rc = rover_model_to_json(model, buf, need, NULL)) != ROVER_OK) return die("rover_model_to_json", rc);
        fputs(buf, stdout);
        free(buf);
        rover_model_destroy(model);
        return 0;
    }

    if (strcmp(cmd, "trace") == 0) {
        if (argc != 5 && argc != 6) return usage();
        int threshold = atoi(argv[2]);
        uint64_t episodes = strtoull(argv[3], NULL, 10);
        uint64_t seed = strtoull(argv[4], NULL, 10);
        if ((rc = make_model(&model, argc == 6 ? argv[5] : NULL)) != ROVER_OK) return die("model", rc);
        rover_sim *sim = NULL;
        if ((rc = rover_sim_create(&sim, model, seed)) != ROVER_OK) return die("rover_sim_create", rc);
        for (uint64_t e = 0; e < episodes; ++e) {
            if ((rc = rover_sim_reset(sim, seed, e)) != ROVER_OK) return die("rover_sim_reset", rc);
            int done = 0;
            double obs[ROVER_OBS_SIZE], r, g;
            uint64_t steps;
            for (;;) {
                if ((rc = rover_sim_observe(sim, obs, ROVER_OBS_SIZE)) != ROVER_OK) return die("rover_sim_observe", rc);
                printf("%a,%a;", obs[ROVER_OBS_TIME], obs[ROVER_OBS_BATTERY]);
                if (done) break;
                int c = obs[ROVER_OBS_IMPORTANCE] >= threshold ? ROVER_CHOICE_INVESTIGATE : ROVER_CHOICE_LEAVE;
                if ((rc = rover_sim_decide(sim, c, &r, &done)) != ROVER_OK) return die("rover_sim_decide", rc);
            }
            rover_sim_total_reward(sim, &g);
            rover_sim_step_count(sim, &steps);
            printf(" %a %" PRIu64 "\n", g, steps);
        }
        rover_sim_destroy(sim);
        rover_model_destroy(model);
        return 0;
    }

    if (strcmp(cmd, "choose") == 0) {
        if (argc != 5 && argc != 6) return usage();
        int threshold = atoi(argv[2]);
        uint64_t episodes = strtoull(argv[3], NULL, 10);
        uint64_t seed = strtoull(argv[4], NULL, 10);
        if ((rc = make_model(&model, argc == 6 ? argv[5] : NULL)) != ROVER_OK) return die("model", rc);
        double kd = 1, hd = 0;
        rover_model_get(model, "candidate_sites", &kd);
        rover_model_get(model, "hidden_difficulty", &hd);
        const int k = (int)kd, hidden = hd != 0;
        rover_sim *sim = NULL;
        if ((rc = rover_sim_create(&sim, model, seed)) != ROVER_OK) return die("rover_sim_create", rc);
        for (uint64_t e = 0; e < episodes; ++e) {
            if ((rc = rover_sim_reset(sim, seed, e)) != ROVER_OK) return die("rover_sim_reset", rc);
            int done = 0;
            double obs[ROVER_OBS_SIZE], b[ROVER_BELIEF_SIZE], r, g;
            double cand[ROVER_MAX_CANDIDATES * ROVER_CANDIDATE_SIZE];
            uint32_t steps32;
            uint64_t steps;
            for (;;) {
                if ((rc = rover_sim_observe(sim, obs, ROVER_OBS_SIZE)) != ROVER_OK) return die("rover_sim_observe", rc);
                printf("%a %a %d %d ", obs[ROVER_OBS_TIME], obs[ROVER_OBS_BATTERY], (int)obs[ROVER_OBS_DIFFICULTY],
                       (int)obs[ROVER_OBS_IMPORTANCE]);
                if (hidden) {
                    if ((rc = rover_sim_belief(sim, b, ROVER_BELIEF_SIZE)) != ROVER_OK) return die("rover_sim_belief", rc);
                    printf("%a %a %a ", b[0], b[1], b[2]);
                }
                if (done) break;
                if (obs[ROVER_OBS_IMPORTANCE] >= threshold) {
                    if ((rc = rover_sim_investigate(sim, &r, &done, &steps32)) != ROVER_OK) return die("investigate", rc);
                    printf("I %u ", (unsigned)steps32);
                    if (hidden) {
                        if ((rc = rover_sim_belief(sim, b, ROVER_BELIEF_SIZE)) != ROVER_OK) return die("belief", rc);
                        printf("%a %a %a ", b[0], b[1], b[2]);
                    }
                    if (done) continue;
                }
                if (k > 1) {
                    int departed = 0;
                    do {
                        if ((rc = rover_sim_depart(sim, &departed, &r, &done)) != ROVER_OK) return die("depart", rc);
                        printf("D %d ", departed);
                    } while (!departed && !done);
                    if (done) continue;
                    size_t n = 0;
                    if ((rc = rover_sim_candidates(sim, cand, sizeof cand / sizeof cand[0], &n)) != ROVER_OK) {
                        return die("rover_sim_candidates", rc);
                    }
                    size_t pick = 0;
                    for (size_t c = 0; c < n; ++c) {
                        const double *x = cand + c * ROVER_CANDIDATE_SIZE;
                        printf("%d %d %a ", (int)x[ROVER_CANDIDATE_IMPORTANCE], (int)x[ROVER_CANDIDATE_DIFFICULTY],
                               x[ROVER_CANDIDATE_TRAVERSE_TIME]);
                        if (x[ROVER_CANDIDATE_TRAVERSE_TIME] < cand[pick * ROVER_CANDIDATE_SIZE + ROVER_CANDIDATE_TRAVERSE_TIME]) {
                            pick = c;
                        }
                    }
                    if ((rc = rover_sim_leave_to(sim, pick, &r, &done)) != ROVER_OK) return die("rover_sim_leave_to", rc);
                    printf("L %d %a ", (int)pick, r);
                } else {
                    if ((rc = rover_sim_decide(sim, ROVER_CHOICE_LEAVE, &r, &done)) != ROVER_OK) return die("decide", rc);
                    printf("L %a ", r);
                }
            }
            rover_sim_total_reward(sim, &g);
            rover_sim_step_count(sim, &steps);
            printf("%a %" PRIu64 "\n", g, steps);
        }
        rover_sim_destroy(sim);
        rover_model_destroy(model);
        return 0;
    }

    int want_returns = strcmp(cmd, "returns") == 0;
    if (!want_returns && strcmp(cmd, "summary") != 0) return usage();
    if (argc != 5 && argc != 6) return usage();
    int threshold = atoi(argv[2]);
    uint64_t episodes = strtoull(argv[3], NULL, 10);
    uint64_t seed = strtoull(argv[4], NULL, 10);
    if ((rc = make_model(&model, argc == 6 ? argv[5] : NULL)) != ROVER_OK) return die("model", rc);
    rover_policy *policy = NULL;
    if ((rc = rover_policy_create_threshold(&policy, threshold)) != ROVER_OK) return die("policy", rc);
    double *returns = NULL;
    if (want_returns) {
        returns = malloc(episodes * sizeof *returns);
        if (!returns) return 1;
    }
    rover_summary s;
    rc = rover_evaluate(model, policy, episodes, seed, 1, &s, returns, returns ? episodes : 0);
    if (rc != ROVER_OK) return die("rover_evaluate", rc);
    if (want_returns) {
        for (uint64_t i = 0; i < episodes; ++i) printf("%a\n", returns[i]);
    } else {
        printf("%" PRIu64 " %.17g %.17g %.17g\n", s.episodes, s.mean, s.sd, s.se);
    }
    free(returns);
    rover_policy_destroy(policy);
    rover_model_destroy(model);
    return 0;
}
