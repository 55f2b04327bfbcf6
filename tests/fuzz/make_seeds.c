/* Writes the seed corpora of the fuzz targets, made with the library itself
 * (valid files) plus a few malformed ones:
 *
 *   make_fuzz_seeds OUTDIR      -> OUTDIR/params, OUTDIR/files, OUTDIR/api, OUTDIR/solver
 *
 * scripts/fuzz.sh --seed runs it and merges the result into the saved
 * corpus (tests/fuzz/corpus). */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/experimental.h"
#include "rover-mdp/rover.h"

static const char *outdir;

static void die(const char *what) {
    fprintf(stderr, "make_fuzz_seeds: %s: %s\n", what, rover_last_error());
    exit(1);
}

#define OK(expr)                          \
    do {                                  \
        if ((expr) != ROVER_OK) die(#expr); \
    } while (0)

static const char *path(const char *sub, const char *name) {
    static char buf[4][1024];
    static int k;
    k = (k + 1) & 3;
    snprintf(buf[k], sizeof buf[k], "%s/%s/%s", outdir, sub, name);
    return buf[k];
}

static void write_bytes(const char *sub, const char *name, const void *data, size_t n) {
    FILE *f = fopen(path(sub, name), "wb");
    if (!f || fwrite(data, 1, n, f) != n || fclose(f) != 0) {
        fprintf(stderr, "make_fuzz_seeds: cannot write %s\n", path(sub, name));
        exit(1);
    }
}

static void write_text(const char *sub, const char *name, const char *text) {
    write_bytes(sub, name, text, strlen(text));
}

static void params_seeds(void) {
    rover_model *m;
    OK(rover_model_create(&m));
    OK(rover_model_save(m, path("params", "default.json")));
    OK(rover_model_set(m, "day_length", 8.5));
    OK(rover_model_set(m, "storage_capacity", 2));
    OK(rover_model_set(m, "spectrometer_success_hard", 0.125));
    OK(rover_model_set(m, "investigate_max_spectrometer_runs", 3));
    OK(rover_model_set(m, "start_importance", 9));
    OK(rover_model_save(m, path("params", "custom.json")));
    rover_model_destroy(m);

    write_text("params", "minimal.json", "{}");
    write_text("params", "header-only.json", "{\"format\": \"rover-mdp/params\", \"version\": 1}");
    write_text("params", "compact.json",
               "{\"day_length\":1,\"battery_capacity\":0.1,\"battery_initial\":0,\"picture_energy\":0,"
               "\"spectrometer_energy\":0,\"traverse_energy_rate\":0,\"wait_time\":0.001,\"picture_time_min\":1e-3,"
               "\"picture_time_max\":24,\"reward_pictures2_spectrometer1\":1000,\"start_difficulty\":2}");
    /* Malformed: each should be refused with a clear message. */
    write_text("params", "bad-unknown-key.json", "{\"day_lenght\": 12}");
    write_text("params", "bad-range.json", "{\"day_length\": 0.5}");
    write_text("params", "bad-integer.json", "{\"storage_capacity\": 2.5}");
    write_text("params", "bad-order.json", "{\"picture_time_min\": 0.3, \"picture_time_max\": 0.2}");
    write_text("params", "bad-version.json", "{\"format\": \"rover-mdp/params\", \"version\": 2}");
    write_text("params", "bad-format.json", "{\"format\": \"rover-mdp/policy\"}");
    write_text("params", "bad-type.json", "{\"day_length\": \"12\"}");
    write_text("params", "bad-overflow.json", "{\"day_length\": 1e400}");
    write_text("params", "bad-truncated.json", "{\"day_length\": 12, \"battery_cap");
    write_text("params", "bad-array.json", "[1, 2, 3]");
    write_text("params", "bad-deep.json",
               "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]");
    write_text("params", "bad-utf8.json", "{\"\xff\xfe\": 1}");
    write_bytes("params", "bad-nul.json", "{\"day_length\": 1\0}", 18);
}

static void files_seeds(void) {
    rover_model *m;
    OK(rover_model_create(&m));
    rover_policy *p;
    OK(rover_policy_create_threshold(&p, 6));
    OK(rover_policy_save(p, m, path("files", "threshold.json")));
    rover_policy_destroy(p);

    rover_abstraction *a;
    OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
    size_t states = 0;
    OK(rover_abstraction_state_count(a, &states));
    int32_t *choices = malloc(states * sizeof *choices);
    for (size_t i = 0; i < states; ++i) choices[i] = (int32_t)((i % 10) >= 4 + (i / 10) % 3);
    OK(rover_policy_create_tabular(&p, a, choices, states));
    OK(rover_policy_save(p, m, path("files", "tabular.json")));
    rover_policy_destroy(p);
    free(choices);
    rover_abstraction_destroy(a);

    OK(rover_abstraction_create(&a, m, 2, 2, 2, 3));
    rover_learner *l;
    OK(rover_learner_create(&l, m, a, 11));
    OK(rover_learner_set(l, "epsilon", 0.2));
    OK(rover_learner_run(l, 20));
    OK(rover_learner_save(l, path("files", "learner.json")));
    OK(rover_learner_policy(l, &p));
    OK(rover_policy_save(p, m, path("files", "tabular-bins.json")));
    rover_policy_destroy(p);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);

    /* Made for another model: loads only with ROVER_LOAD_ALLOW_MODEL_MISMATCH. */
    rover_model *other;
    OK(rover_model_clone(&other, m));
    OK(rover_model_set(other, "reward_pictures2_spectrometer1", 3));
    OK(rover_policy_create_threshold(&p, 3));
    OK(rover_policy_save(p, other, path("files", "threshold-other-model.json")));
    rover_policy_destroy(p);
    rover_model_destroy(other);
    rover_model_destroy(m);

    write_text("files", "bad-kind.json",
               "{\"format\":\"rover-mdp/policy\",\"version\":1,\"model_fingerprint\":\"0\",\"kind\":\"neural\"}");
    write_text("files", "bad-threshold.json",
               "{\"format\":\"rover-mdp/policy\",\"version\":1,\"model_fingerprint\":\"0\",\"kind\":\"threshold\","
               "\"threshold\":11}");
    write_text("files", "bad-version.json", "{\"format\":\"rover-mdp/policy\",\"version\":7}");
    write_text("files", "bad-choices.json",
               "{\"format\":\"rover-mdp/policy\",\"version\":1,\"model_fingerprint\":\"0\",\"kind\":\"tabular\","
               "\"abstraction\":{\"time_bins\":1,\"battery_bins\":1,\"storage_bins\":1,\"difficulty_bins\":1,"
               "\"day_length\":12,\"battery_capacity\":10,\"storage_capacity\":4},\"choices\":[0,1,2]}");
    write_text("files", "bad-bins.json",
               "{\"format\":\"rover-mdp/policy\",\"version\":1,\"model_fingerprint\":\"0\",\"kind\":\"tabular\","
               "\"abstraction\":{\"time_bins\":1024,\"battery_bins\":1024,\"storage_bins\":5,\"difficulty_bins\":3,"
               "\"day_length\":12,\"battery_capacity\":10,\"storage_capacity\":4},\"choices\":[]}");
    write_text("files", "bad-learner-q.json",
               "{\"format\":\"rover-mdp/learner\",\"version\":1,\"model_fingerprint\":\"0\","
               "\"abstraction\":{\"time_bins\":1,\"battery_bins\":1,\"storage_bins\":1,\"difficulty_bins\":1,"
               "\"day_length\":12,\"battery_capacity\":10,\"storage_capacity\":4},"
               "\"settings\":{\"alpha\":0.01,\"epsilon\":0.3,\"initial_q\":0},\"seed\":1,\"episodes\":3,"
               "\"q\":[[0,1e400],[0,0],[0,0],[0,0],[0,0],[0,0],[0,0],[0,0],[0,0],[0,0]],"
               "\"visits\":[[0,0],[0,0],[0,0],[0,0],[0,0],[0,0],[0,0],[0,0],[0,0],[0,0]]}");
    write_text("files", "bad-truncated.json", "{\"format\":\"rover-mdp/learner\",\"version\":1,\"abstr");
    write_text("files", "bad-deep.json",
               "{\"a\":[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]}");
    write_text("files", "empty.json", "");
}

/* API programs: opcode bytes as decoded by fuzz_api.c (op % 34). */
static void api_seeds(void) {
    /* model 0; abstraction 0 (6 time bins); learner 0; run; policy from
     * learner; evaluate; save policy; load policy; batch 0; reset; steps. */
    static const unsigned char learn[] = {
        0, 0,                         /* model_create slot 0 */
        15, 0, 0, 5, 9, 9, 9,         /* abstraction slot 0 from model 0: 6,1,1,1 */
        23, 0, 0, 1, 0, 9, 3,         /* learner slot 0 */
        25, 0, 2, 3,                  /* run 4 episodes */
        26, 0, 2, 0, 1,               /* queries, policy into slot 1 */
        21, 0, 1, 5, 2, 6, 1, 4, 8,   /* evaluate model 0 policy 1 */
        22, 1, 1, 0, 6,               /* save policy 1 for model 0 to a.json */
        22, 0, 2, 0, 6, 0,            /* load it into slot 2 */
        28, 0, 0, 1, 0, 3, 1, 1,      /* batch slot 0, abstraction, n = 2, choice mode */
        29, 0, 5, 7, 3,               /* reset */
        30, 0, 1, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xf0, 1,
        30, 0, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0xf0, 1,
        27, 0, 5,                     /* save learner to b.json */
        23, 1, 0, 0, 5, 0,            /* load learner from b.json */
    };
    write_bytes("api", "learn-save-load.bin", learn, sizeof learn);

    static const unsigned char sim[] = {
        0, 1,                         /* model slot 1 */
        4, 1, 0, 0, 0, 1,             /* day_length = max */
        4, 1, 14, 0, 0, 0,            /* wait_time = min */
        9, 0, 1, 7, 3,                /* sim slot 0 */
        11, 0, 3, 0, 2,               /* step picture */
        11, 0, 3, 0, 3,               /* step spectrometer */
        12, 0, 7,                     /* investigate */
        13, 0, 3, 1,                  /* decide leave */
        14, 0, 7, 1,                  /* observe */
        15, 1, 1, 5, 2, 7, 4,         /* abstraction slot 1 */
        16, 1, 0, 1, 3, 1,            /* index */
        10, 0, 1, 7, 2, 6, 0, 0, 0, 0,/* reset */
        17, 3, 1, 7,                  /* threshold 5 */
        19, 2, 1, 0, 3, 1,            /* callback policy */
        21, 1, 2, 4, 2, 1, 0,         /* evaluate callback policy */
        31, 3, 3, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 1, 0, 1,
        32, 5, 0, 0, 0, 1, 1, 3, 0xff,
        6, 1, 0, 1,
        7, 1, 6,
        3, 2, 6,                      /* model from a.json */
    };
    write_bytes("api", "sim-steps.bin", sim, sizeof sim);

    static const unsigned char misuse[] = {
        9, 4, 4, 0,                   /* sim with NULL out / NULL model */
        11, 4, 3, 0, 1,               /* step NULL sim */
        15, 0, 4, 0, 0, 0, 0,         /* abstraction from NULL model, 0 bins */
        18, 0, 4, 3,                  /* tabular with NULL abstraction */
        21, 4, 4, 0,                  /* evaluate NULL, NULL */
        23, 0, 4, 1, 4,               /* learner NULL model */
        28, 0, 4, 0, 0,               /* batch NULL model */
        30, 4,                        /* batch step NULL */
        24, 4, 0, 1, 0,               /* learner set NULL */
        25, 4, 2,                     /* learner run NULL */
        33, 0, 0, 33, 1, 2,           /* destroy empty slots */
    };
    write_bytes("api", "misuse.bin", misuse, sizeof misuse);

    unsigned char rnd[256];
    unsigned x = 12345;
    for (int k = 0; k < 4; ++k) {
        for (size_t i = 0; i < sizeof rnd; ++i) {
            x = x * 1103515245u + 12345u;
            rnd[i] = (unsigned char)(x >> 16);
        }
        char name[32];
        snprintf(name, sizeof name, "random-%d.bin", k);
        write_bytes("api", name, rnd, sizeof rnd);
    }
}

/* A solver-policy file as fuzz_solver reads it: the control byte (the
 * model, and 4: repair the checksum), then the file. */
static void solver_seed(const char *name, unsigned control, const rover_model *m, int actions) {
    rover_solver_options o;
    OK(rover_solver_options_init(&o, ROVER_SOLVER_OPTIONS_VERSION));
    o.actions = actions;
    o.time_step = 0.1; /* the default model's coarsest legal grid: 120 x 1 x 5 cells */
    o.battery_step = 10.0;
    o.threads = 1;
    rover_solver *s;
    OK(rover_solver_create(&s, m, &o));
    OK(rover_solver_run(s, NULL, NULL));
    rover_policy *p;
    OK(rover_solver_policy(s, &p));
    const char *tmp = path("solver", "tmp.pol");
    OK(rover_policy_save(p, m, tmp));
    FILE *f = fopen(tmp, "rb");
    if (!f) die("reading the solver policy back");
    static unsigned char buf[1 << 20];
    buf[0] = (unsigned char)control;
    size_t n = 1 + fread(buf + 1, 1, sizeof buf - 1, f);
    fclose(f);
    remove(tmp);
    write_bytes("solver", name, buf, n);
    rover_policy_destroy(p);
    rover_solver_destroy(s);
}

static void solver_seeds(void) {
    rover_model *base, *k2, *hidden;
    OK(rover_model_create(&base));
    OK(rover_model_clone(&k2, base));
    OK(rover_model_set(k2, "candidate_sites", 2));
    OK(rover_model_clone(&hidden, base));
    OK(rover_model_set(hidden, "hidden_difficulty", 1));
    solver_seed("macro.bin", 0, base, ROVER_SOLVER_MACRO);
    solver_seed("macro-repair.bin", 4, base, ROVER_SOLVER_MACRO);
    solver_seed("primitive-repair.bin", 4, base, ROVER_SOLVER_PRIMITIVE);
    solver_seed("k2-macro-repair.bin", 5, k2, ROVER_SOLVER_MACRO);
    solver_seed("hidden-macro-repair.bin", 6, hidden, ROVER_SOLVER_MACRO);
    /* Malformed: a header alone, a header without its payload. */
    write_text("solver", "header-only.bin", "\x04{\"format\":\"rover-mdp/solver-policy\",\"version\":1}");
    rover_model_destroy(base);
    rover_model_destroy(k2);
    rover_model_destroy(hidden);
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s OUTDIR\n", argv[0]);
        return 2;
    }
    outdir = argv[1];
    const char *subs[] = {"", "params", "files", "api", "solver"};
    for (int i = 0; i < 5; ++i) {
        char d[1024];
        snprintf(d, sizeof d, "%s/%s", outdir, subs[i]);
        if (mkdir(d, 0777) != 0 && errno != EEXIST) {
            fprintf(stderr, "make_fuzz_seeds: cannot create %s: %s\n", d, strerror(errno));
            return 1;
        }
    }
    params_seeds();
    files_seeds();
    api_seeds();
    solver_seeds();
    printf("seeds written to %s/{params,files,api,solver}\n", outdir);
    return 0;
}
