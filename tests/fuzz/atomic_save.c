/* A failed or interrupted save never replaces a good file.
 *
 * Every save goes through one atomic save (AtomicFile in
 * src/util/save_path.hpp): the text is written to a
 * temporary file beside the destination, flushed and fsync'ed, then renamed
 * over it. This test saves a good file, then makes later saves of other
 * content fail in several ways and checks each time that the call reports
 * ROVER_E_IO, that the old file is byte-for-byte intact and still loads, and
 * that no temporary file is left behind:
 *
 *   1. file size limit (RLIMIT_FSIZE, SIGXFSZ ignored): write() fails with
 *      EFBIG part-way, as on a full disk;
 *   2. a full device: the temporary name is planted as a symlink to
 *      /dev/full (the library must not write through it, or if it does, the
 *      write fails with ENOSPC);
 *   3. the temporary name is taken by a directory;
 *   4. the destination is a directory (rename fails);
 *   5. a directory that does not exist;
 *   6. an interrupted save: a child process is killed by SIGXFSZ in the
 *      middle of writing (the old file survives; only a stale temporary
 *      file may remain, never a truncated destination);
 *   7. a save larger than the loaders accept (ROVER_E_LIMIT, nothing written);
 *   8. a FIFO at the destination: refused at once (ROVER_E_IO), never opened
 *      (which would block) and never replaced;
 *   9. a symlink at the destination: replaced by the new file, its target
 *      untouched.
 *
 * The writers: rover_model_save, rover_policy_save (a threshold policy and
 * a solver policy), rover_learner_save and rover_solver_export (which
 * streams its text through the same save).
 *
 * Works as root (no reliance on permission bits). Prints "N passed, 0 failed". */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE
#endif

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/experimental.h"
#include "rover-mdp/rover.h"

static int passed, failed;
static char dir[256];

#define CHECK(cond, ...)                                         \
    do {                                                         \
        if (cond) {                                              \
            ++passed;                                            \
        } else {                                                 \
            ++failed;                                            \
            fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__); \
            fprintf(stderr, __VA_ARGS__);                        \
            fputc('\n', stderr);                                 \
        }                                                        \
    } while (0)

static char *slurp(const char *path, size_t *n) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 1 << 16, len = 0, r;
    char *buf = malloc(cap);
    while ((r = fread(buf + len, 1, cap - len, f)) > 0) {
        len += r;
        if (len == cap) buf = realloc(buf, cap *= 2);
    }
    fclose(f);
    *n = len;
    return buf;
}

static int same_content(const char *path, const char *text, size_t n) {
    size_t m = 0;
    char *got = slurp(path, &m);
    int same = got && m == n && memcmp(got, text, n) == 0;
    free(got);
    return same;
}

/* Names in the test directory other than the expected ones. */
static int strays(const char *const *expected, size_t nexp) {
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        int ok = 0;
        for (size_t i = 0; i < nexp; ++i) ok |= !strcmp(e->d_name, expected[i]);
        if (!ok) {
            fprintf(stderr, "  stray file: %s\n", e->d_name);
            ++n;
        }
    }
    closedir(d);
    return n;
}

static void remove_prefixed(const char *prefix) {
    DIR *d = opendir(dir);
    struct dirent *e;
    char p[1024];
    while (d && (e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, prefix, strlen(prefix)) != 0) continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        unlink(p);
    }
    if (d) closedir(d);
}

static void rm_rf(const char *path) {
    struct stat st;
    if (lstat(path, &st) != 0) return;
    if (S_ISDIR(st.st_mode)) {
        DIR *d = opendir(path);
        struct dirent *e;
        char p[1024];
        while (d && (e = readdir(d)) != NULL) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
            snprintf(p, sizeof p, "%s/%s", path, e->d_name);
            rm_rf(p);
        }
        if (d) closedir(d);
        rmdir(path);
    } else {
        unlink(path);
    }
}

static void cleanup(void) { rm_rf(dir); }

/* A model whose dump differs from the default (and is larger than 64 bytes). */
static rover_model *other_model(void) {
    rover_model *m = NULL;
    if (rover_model_create(&m) != ROVER_OK || rover_model_set(m, "day_length", 9.75) != ROVER_OK) abort();
    return m;
}

typedef int (*save_fn)(const char *path, void *ctx);

static int save_model(const char *path, void *ctx) { return rover_model_save((rover_model *)ctx, path); }

typedef struct {
    rover_policy *p;
    rover_model *m;
} policy_ctx;
static int save_policy(const char *path, void *ctx) {
    policy_ctx *c = ctx;
    return rover_policy_save(c->p, c->m, path);
}
static int save_learner(const char *path, void *ctx) { return rover_learner_save((rover_learner *)ctx, path); }
static int save_export(const char *path, void *ctx) { return rover_solver_export((rover_solver *)ctx, path); }

/* Case 1: RLIMIT_FSIZE below the file size, SIGXFSZ ignored: EFBIG. */
static void case_fsize(const char *what, const char *path, save_fn save, void *ctx, const char *good, size_t n) {
    struct rlimit old, lim;
    getrlimit(RLIMIT_FSIZE, &old);
    void (*prev)(int) = signal(SIGXFSZ, SIG_IGN);
    lim = old;
    lim.rlim_cur = 64;
    setrlimit(RLIMIT_FSIZE, &lim);
    int rc = save(path, ctx);
    int err = errno;
    setrlimit(RLIMIT_FSIZE, &old);
    signal(SIGXFSZ, prev);
    CHECK(rc == ROVER_E_IO, "%s: save over the file size limit returned %s (%s)", what, rover_status_name(rc),
          rover_last_error());
    CHECK(rc != ROVER_OK && rover_last_error()[0] != '\0', "%s: no message", what);
    CHECK(same_content(path, good, n), "%s: the good file changed after a failed save (errno %d)", what, err);
}

/* The library names its temporary "<dir>/.rover-tmp.<pid>.<n>.<name>"
 * (<n> a per-process counter); the candidate n of path. */
static void temp_name(char *buf, size_t cap, const char *path, long pid, int n) {
    const char *slash = strrchr(path, '/');
    int dlen = slash ? (int)(slash - path) : 1;
    snprintf(buf, cap, "%.*s/.rover-tmp.%ld.%d.%s", dlen, slash ? path : ".", pid, n, slash ? slash + 1 : path);
}

enum { kPlanted = 400 }; /* more than the counter reaches in this program */

/* Case 2: the temporary names are symlinks to /dev/full. */
static void case_full_device(const char *what, const char *path, save_fn save, void *ctx, const char *good, size_t n) {
    char tmp[600];
    for (int i = 0; i < kPlanted; ++i) {
        temp_name(tmp, sizeof tmp, path, (long)getpid(), i);
        if (symlink("/dev/full", tmp) != 0) perror("symlink");
    }
    int rc = save(path, ctx);
    /* Either it refuses the planted names and writes elsewhere (OK, new
     * content) or it fails (old content); never a mix. */
    if (rc == ROVER_OK) {
        size_t m = 0;
        char *got = slurp(path, &m);
        CHECK(got && !(m == n && memcmp(got, good, n) == 0), "%s: save reported OK but the file did not change", what);
        free(got);
        /* /dev/full must not have been replaced by anything. */
        struct stat st;
        CHECK(stat("/dev/full", &st) == 0 && S_ISCHR(st.st_mode), "/dev/full damaged");
        /* Put the good file back for the next cases. */
        FILE *f = fopen(path, "wb");
        fwrite(good, 1, n, f);
        fclose(f);
    } else {
        CHECK(rc == ROVER_E_IO, "%s: save through /dev/full returned %s", what, rover_status_name(rc));
        CHECK(same_content(path, good, n), "%s: the good file changed after a failed save", what);
    }
    for (int i = 0; i < kPlanted; ++i) {
        temp_name(tmp, sizeof tmp, path, (long)getpid(), i);
        struct stat st;
        CHECK(lstat(tmp, &st) == 0 && S_ISLNK(st.st_mode), "%s: the planted symlink %s was followed or removed", what, tmp);
        unlink(tmp);
    }
}

/* Case 3: the temporary names are directories (every candidate). */
static void case_tmp_is_dir(const char *what, const char *path, save_fn save, void *ctx, const char *good, size_t n) {
    char tmp[600];
    for (int i = 0; i < kPlanted; ++i) {
        temp_name(tmp, sizeof tmp, path, (long)getpid(), i);
        mkdir(tmp, 0700);
    }
    int rc = save(path, ctx);
    if (rc != ROVER_OK) {
        CHECK(rc == ROVER_E_IO, "%s: save with a blocked temporary returned %s", what, rover_status_name(rc));
        CHECK(same_content(path, good, n), "%s: the good file changed", what);
    } else {
        FILE *f = fopen(path, "wb");
        fwrite(good, 1, n, f);
        fclose(f);
    }
    for (int i = 0; i < kPlanted; ++i) {
        temp_name(tmp, sizeof tmp, path, (long)getpid(), i);
        struct stat st;
        CHECK(stat(tmp, &st) == 0 && S_ISDIR(st.st_mode), "%s: the directory in the way was removed", what);
        rmdir(tmp);
    }
}

static void run_cases(const char *what, const char *name, save_fn good_save, void *good_ctx, save_fn bad_save,
                      void *bad_ctx, int (*load_ok)(const char *)) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    CHECK(good_save(path, good_ctx) == ROVER_OK, "%s: first save: %s", what, rover_last_error());
    size_t n = 0;
    char *good = slurp(path, &n);
    CHECK(good && n > 64, "%s: saved file of %zu bytes", what, n);
    if (!good) return;

    case_fsize(what, path, bad_save, bad_ctx, good, n);
    case_full_device(what, path, bad_save, bad_ctx, good, n);
    case_tmp_is_dir(what, path, bad_save, bad_ctx, good, n);

    /* Case 4: destination is a directory. */
    char dpath[600];
    snprintf(dpath, sizeof dpath, "%s/dir-%s", dir, name);
    mkdir(dpath, 0700);
    int rc = bad_save(dpath, bad_ctx);
    struct stat st;
    CHECK(rc == ROVER_E_IO, "%s: save onto a directory returned %s", what, rover_status_name(rc));
    CHECK(stat(dpath, &st) == 0 && S_ISDIR(st.st_mode), "%s: the directory was replaced", what);
    rmdir(dpath);

    /* Case 8: a FIFO at the destination is refused, not opened. */
    snprintf(dpath, sizeof dpath, "%s/fifo-%s", dir, name);
    CHECK(mkfifo(dpath, 0600) == 0, "mkfifo");
    rc = bad_save(dpath, bad_ctx);
    CHECK(rc == ROVER_E_IO && strstr(rover_last_error(), "FIFO"), "%s: save onto a FIFO returned %s (%s)", what,
          rover_status_name(rc), rover_last_error());
    CHECK(lstat(dpath, &st) == 0 && S_ISFIFO(st.st_mode), "%s: the FIFO was replaced", what);
    unlink(dpath);

    /* Case 9: a symlink at the destination is replaced, its target kept. */
    char target[600];
    snprintf(dpath, sizeof dpath, "%s/link-%s", dir, name);
    snprintf(target, sizeof target, "%s/target-%s", dir, name);
    FILE *tf = fopen(target, "wb");
    fputs("precious\n", tf);
    fclose(tf);
    CHECK(symlink(target, dpath) == 0, "symlink");
    rc = bad_save(dpath, bad_ctx);
    CHECK(rc == ROVER_OK, "%s: save onto a symlink returned %s (%s)", what, rover_status_name(rc), rover_last_error());
    CHECK(same_content(target, "precious\n", 9), "%s: the symlink's target was overwritten", what);
    CHECK(lstat(dpath, &st) == 0 && S_ISREG(st.st_mode) && load_ok(dpath), "%s: the symlink was not replaced", what);
    unlink(dpath);
    unlink(target);

    /* Case 5: missing directory. */
    snprintf(dpath, sizeof dpath, "%s/missing/%s", dir, name);
    rc = bad_save(dpath, bad_ctx);
    CHECK(rc == ROVER_E_IO, "%s: save into a missing directory returned %s", what, rover_status_name(rc));

    /* Case 6: the process dies in the middle of the write. */
    fflush(NULL);
    pid_t child = fork();
    if (child == 0) {
        struct rlimit lim;
        getrlimit(RLIMIT_FSIZE, &lim);
        lim.rlim_cur = 32;
        setrlimit(RLIMIT_FSIZE, &lim);
        signal(SIGXFSZ, SIG_DFL);
        bad_save(path, bad_ctx);
        _exit(0); /* not reached: SIGXFSZ kills the child */
    }
    int status = 0;
    waitpid(child, &status, 0);
    CHECK(WIFSIGNALED(status) && WTERMSIG(status) == SIGXFSZ, "%s: the child was not killed mid-write (status %d)",
          what, status);
    CHECK(same_content(path, good, n), "%s: the good file changed after an interrupted save", what);
    /* The dead child's temporary file may remain (".rover-tmp.<pid>..."):
     * it is never the destination. Remove it. */
    char prefix[600];
    snprintf(prefix, sizeof prefix, ".rover-tmp.%ld.", (long)child);
    remove_prefixed(prefix);

    CHECK(load_ok(path), "%s: the good file no longer loads", what);
    const char *expected[] = {name};
    CHECK(strays(expected, 1) == 0, "%s: temporary files left behind", what);

    /* Finally a save that works replaces the file. */
    CHECK(bad_save(path, bad_ctx) == ROVER_OK, "%s: a normal save failed: %s", what, rover_last_error());
    CHECK(!same_content(path, good, n), "%s: a successful save did not replace the file", what);
    CHECK(load_ok(path), "%s: the new file does not load", what);
    CHECK(strays(expected, 1) == 0, "%s: temporary files left behind after a good save", what);
    unlink(path);
    free(good);
}

static rover_model *g_default;

static int load_model(const char *path) {
    rover_model *m = NULL;
    int ok = rover_model_create_from_file(&m, path) == ROVER_OK;
    rover_model_destroy(m);
    return ok;
}
static int load_policy(const char *path) {
    rover_policy *p = NULL;
    int ok = rover_policy_load(&p, g_default, path, ROVER_LOAD_ALLOW_MODEL_MISMATCH) == ROVER_OK;
    rover_policy_destroy(p);
    return ok;
}
static int load_learner(const char *path) {
    rover_learner *l = NULL;
    int ok = rover_learner_load(&l, g_default, path, 0) == ROVER_OK;
    rover_learner_destroy(l);
    return ok;
}

static rover_model *g_small;

static int load_small_policy(const char *path) {
    rover_policy *p = NULL;
    int ok = rover_policy_load(&p, g_small, path, 0) == ROVER_OK;
    rover_policy_destroy(p);
    return ok;
}

/* An export is whole when it has its header and ends with a line. */
static int load_export(const char *path) {
    size_t n = 0;
    char *text = slurp(path, &n);
    int ok = text && n > 100 && strncmp(text, "# rover-mdp optimistic MDP", 26) == 0 && strstr(text, "\nstates ") &&
             text[n - 1] == '\n';
    free(text);
    return ok;
}

int main(void) {
    const char *base = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/rover-atomic-XXXXXX", base && base[0] ? base : "/tmp");
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    atexit(cleanup);

    rover_model *other = other_model();
    if (rover_model_create(&g_default) != ROVER_OK) return 1;
    run_cases("model", "params.json", save_model, g_default, save_model, other, load_model);

    rover_policy *p6 = NULL, *p2 = NULL;
    rover_policy_create_threshold(&p6, 6);
    rover_policy_create_threshold(&p2, 2);
    policy_ctx good = {p6, g_default}, bad = {p2, other};
    run_cases("policy", "policy.json", save_policy, &good, save_policy, &bad, load_policy);

    rover_abstraction *a = NULL;
    rover_learner *l1 = NULL, *l2 = NULL;
    rover_abstraction_create(&a, g_default, 6, 1, 1, 1);
    rover_learner_create(&l1, g_default, a, 1);
    rover_learner_create(&l2, g_default, a, 2);
    rover_learner_run(l2, 50);
    run_cases("learner", "learner.json", save_learner, l1, save_learner, l2, load_learner);

    /* The solver's writers: a solver policy and the streamed export. */
    {
        rover_model *small = NULL;
        rover_model_create(&small);
        rover_model_set(small, "day_length", 1.0);
        rover_model_set(small, "storage_capacity", 1.0);
        g_small = small;
        rover_solver_options o;
        rover_solver_options_init(&o, ROVER_SOLVER_OPTIONS_VERSION);
        o.actions = ROVER_SOLVER_PRIMITIVE;
        o.time_step = 0.1;
        o.battery_step = 5.0;
        o.threads = 1;
        rover_solver *s1 = NULL, *s2 = NULL;
        CHECK(rover_solver_create(&s1, small, &o) == ROVER_OK, "solver: %s", rover_last_error());
        o.battery_step = 2.5;
        CHECK(rover_solver_create(&s2, small, &o) == ROVER_OK, "solver: %s", rover_last_error());
        run_cases("export", "mdp.txt", save_export, s1, save_export, s2, load_export);
        CHECK(rover_solver_run(s1, NULL, NULL) == ROVER_OK && rover_solver_run(s2, NULL, NULL) == ROVER_OK, "solve");
        rover_policy *sp1 = NULL, *sp2 = NULL;
        CHECK(rover_solver_policy(s1, &sp1) == ROVER_OK && rover_solver_policy(s2, &sp2) == ROVER_OK, "policies");
        policy_ctx g1 = {sp1, small}, g2 = {sp2, small};
        run_cases("solver policy", "solver.pol", save_policy, &g1, save_policy, &g2, load_small_policy);
        rover_policy_destroy(sp1);
        rover_policy_destroy(sp2);
        rover_solver_destroy(s1);
        rover_solver_destroy(s2);
        rover_model_destroy(small);
    }

    /* Case 7: a save bigger than the loaders accept (16 MiB) is refused with
     * ROVER_E_LIMIT, and the good file stays: a tabular policy of 1000 x 500
     * x 10 abstract states (within ROVER_MAX_ABSTRACT_STATES) dumps to ~25 MB.
     * (Learners that large are saved in the binary format of version 2.) */
    {
        char path[512];
        snprintf(path, sizeof path, "%s/big-policy.json", dir);
        CHECK(save_policy(path, &good) == ROVER_OK, "big: first save");
        size_t n = 0;
        char *good_text = slurp(path, &n);
        rover_abstraction *big = NULL;
        rover_policy *pbig = NULL;
        CHECK(rover_abstraction_create(&big, g_default, 1000, 500, 1, 1) == ROVER_OK, "big abstraction");
        size_t states = 5000000;
        int32_t *choices = calloc(states, sizeof *choices);
        CHECK(choices && rover_policy_create_tabular(&pbig, big, choices, states) == ROVER_OK, "big policy");
        int rc = rover_policy_save(pbig, g_default, path);
        CHECK(rc == ROVER_E_LIMIT, "an oversized save returned %s (%s)", rover_status_name(rc), rover_last_error());
        CHECK(good_text && same_content(path, good_text, n), "an oversized save changed the good file");
        CHECK(load_policy(path), "the good file no longer loads after an oversized save");
        const char *expected[] = {"big-policy.json"};
        CHECK(strays(expected, 1) == 0, "an oversized save left files behind");
        unlink(path);
        free(good_text);
        free(choices);
        rover_policy_destroy(pbig);
        rover_abstraction_destroy(big);
    }

    rover_learner_destroy(l1);
    rover_learner_destroy(l2);
    rover_abstraction_destroy(a);
    rover_policy_destroy(p6);
    rover_policy_destroy(p2);
    rover_model_destroy(other);
    rover_model_destroy(g_default);
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
