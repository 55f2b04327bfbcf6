/*
 * Hardening, round two (docs/hardening.md#hardening_round2): one test per
 * defect of the fault-injection pass and per other place of the same class.
 *
 * - out of memory: the status, never an abort, at every memory limit of a
 *   range (parse of an accepted document, load of a learner, evaluation);
 * - the parse's memory bounded by the input (shapes no file has refused),
 *   duplicate keys refused;
 * - saves: devices, FIFOs, directories and symlinks to them refused and left
 *   alone, long names, empty path, the temporary's name and place;
 * - messages: control and non-UTF-8 bytes of file names, keys and field
 *   values escaped;
 * - counters loaded from a file saturate (visits), a learner's choices are
 *   checked against its q, Welch on zero variances says so.
 */
#include "test_common.h"

#include <fcntl.h>
#include <sys/wait.h>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define TEST_SANITIZED 1
#endif
#endif
#ifndef TEST_SANITIZED
#define TEST_SANITIZED 0
#endif

/* ------------------------------------------------------------------------ */
/* Helpers                                                                  */

/* Printable ASCII only: no control byte, no byte >= 0x80 (the messages
 * quote only ASCII names here, and escape everything else). */
static void expect_printable_message(void) {
    const unsigned char *m = (const unsigned char *)rover_last_error();
    for (; *m; ++m) {
        if (*m < 0x20 || *m >= 0x7f) {
            print_error("rover_last_error() has the raw byte 0x%02x: \"%s\"\n", *m, rover_last_error());
            fail();
        }
    }
}

static char *join(const char *dir, const char *name) {
    size_t n = strlen(dir) + strlen(name) + 2;
    char *p = malloc(n);
    assert_non_null(p);
    snprintf(p, n, "%s/%s", dir, name);
    return p;
}

/* Entries of dir whose name starts with the temporaries' prefix. */
static int temporaries_in(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, ".rover-tmp.", 11) == 0) ++n;
    }
    closedir(d);
    return n;
}

/* Virtual memory of this process now, in bytes (from /proc/self/statm). */
static size_t vm_size(void) {
    FILE *f = fopen("/proc/self/statm", "r");
    unsigned long pages = 0;
    if (f) {
        if (fscanf(f, "%lu", &pages) != 1) pages = 0;
        fclose(f);
    }
    return (size_t)pages * (size_t)sysconf(_SC_PAGESIZE);
}

/* Runs fn in a child under RLIMIT_AS = current size + extra; returns the
 * child's exit code (fn's status mapped to 0..255), or 1000 + signal when
 * it was killed (an abort: the defect). */
static int run_with_memory_limit(size_t extra, int (*fn)(void *), void *arg) {
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        struct rlimit lim;
        size_t now = vm_size();
        lim.rlim_cur = lim.rlim_max = (rlim_t)(now + extra);
        setrlimit(RLIMIT_AS, &lim);
        int rc = fn(arg);
        _exit(rc < 0 ? -rc : rc);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) return 1000 + WTERMSIG(status);
    return WEXITSTATUS(status);
}

/* ------------------------------------------------------------------------ */
/* 1. Out of memory: a status, the host alive, at every limit               */

struct doc {
    char *text;
    size_t len;
};

/* [[0,0],[0,0],...]: a shape every learner file has (pairs), accepted by
 * the parser, refused afterwards as "not an object". Its tree costs about
 * 16 times its size, so small limits fail inside the parse. */
static struct doc pairs_document(size_t bytes) {
    struct doc d;
    d.text = malloc(bytes + 8);
    assert_non_null(d.text);
    size_t n = 0;
    d.text[n++] = '[';
    while (n + 7 < bytes) {
        memcpy(d.text + n, "[0,0],", 6);
        n += 6;
    }
    memcpy(d.text + n, "[0,0]]", 6);
    n += 6;
    d.len = n;
    return d;
}

static int parse_doc(void *arg) {
    struct doc *d = arg;
    rover_model *m = NULL;
    int rc = rover_model_create_from_json(&m, d->text, d->len);
    rover_model_destroy(m);
    /* 0: refused as not an object, 2: out of memory, 3: anything else */
    if (rc == ROVER_E_PARSE) return 0;
    if (rc == ROVER_E_NO_MEMORY) return strstr(rover_last_error(), "out of memory") ? 2 : 4;
    return 3;
}

static void oom_parse_any_limit(void **state) {
    (void)state;
    if (TEST_SANITIZED) skip(); /* the sanitizers reserve terabytes of address space */
    struct doc d = pairs_document(2u << 20);
    int saw_oom = 0, saw_ok = 0;
    for (size_t mib = 1; mib <= 81; mib += 5) {
        int rc = run_with_memory_limit(mib << 20, parse_doc, &d);
        if (rc >= 1000) {
            print_error("parse under a limit of +%zu MiB: killed by signal %d (an abort)\n", mib, rc - 1000);
            fail();
        }
        if (rc != 0 && rc != 2) {
            print_error("parse under a limit of +%zu MiB: unexpected result %d\n", mib, rc);
            fail();
        }
        saw_oom |= rc == 2;
        saw_ok |= rc == 0;
    }
    /* The range really crossed the document's cost. */
    assert_true(saw_oom);
    assert_true(saw_ok);
    free(d.text);
}

struct learner_case {
    const char *path;
    rover_model *model;
};

static int load_learner_case(void *arg) {
    struct learner_case *c = arg;
    rover_learner *l = NULL;
    int rc = rover_learner_load(&l, c->model, c->path, 0);
    rover_learner_destroy(l);
    if (rc == ROVER_OK) return 0;
    if (rc == ROVER_E_NO_MEMORY) return 2;
    return 3;
}

static void oom_learner_load_any_limit(void **state) {
    (void)state;
    if (TEST_SANITIZED) skip();
    char dir[512];
    test_mkdtemp(dir, sizeof dir);
    char *path = join(dir, "big-learner.json");
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    /* Made in a child: the parent's heap must not keep the memory of the
     * save's tree, which the children would reuse under their limit. */
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        rover_abstraction *a = NULL;
        rover_learner *l = NULL;
        int ok = rover_abstraction_create(&a, m, 1024, 4, 1, 1) == ROVER_OK && /* 40960 states, 1 MB */
                 rover_learner_create(&l, m, a, 1) == ROVER_OK && rover_learner_save(l, path) == ROVER_OK;
        _exit(ok ? 0 : 1);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    struct learner_case c = {path, m};
    int saw_oom = 0, saw_ok = 0;
    for (size_t mib = 1; mib <= 61; mib += 6) {
        int rc = run_with_memory_limit(mib << 20, load_learner_case, &c);
        if (rc >= 1000 || (rc != 0 && rc != 2)) {
            print_error("learner load under +%zu MiB: result %d (>= 1000: killed by a signal)\n", mib, rc);
            fail();
        }
        saw_oom |= rc == 2;
        saw_ok |= rc == 0;
    }
    assert_true(saw_oom);
    assert_true(saw_ok);
    rover_model_destroy(m);
    free(path);
    test_rmdir(dir);
}

static int save_learner_case(void *arg) {
    struct learner_case *c = arg;
    rover_abstraction *a = NULL;
    rover_learner *l = NULL;
    int rc = rover_abstraction_create(&a, c->model, 1024, 4, 1, 1);
    if (rc == ROVER_OK) rc = rover_learner_create(&l, c->model, a, 1);
    if (rc == ROVER_OK) rc = rover_learner_save(l, c->path);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    if (rc == ROVER_OK) return 0;
    if (rc == ROVER_E_NO_MEMORY) return 2;
    return 3;
}

/* The save builds a tree of the whole file too. */
static void oom_learner_save_any_limit(void **state) {
    (void)state;
    if (TEST_SANITIZED) skip();
    char dir[512];
    test_mkdtemp(dir, sizeof dir);
    char *path = join(dir, "saved.json");
    struct learner_case c = {path, NULL};
    CHECK_OK(rover_model_create(&c.model));
    int saw_oom = 0, saw_ok = 0;
    for (size_t mib = 1; mib <= 61; mib += 6) {
        int rc = run_with_memory_limit(mib << 20, save_learner_case, &c);
        if (rc >= 1000 || (rc != 0 && rc != 2)) {
            print_error("learner save under +%zu MiB: result %d (>= 1000: killed by a signal)\n", mib, rc);
            fail();
        }
        saw_oom |= rc == 2;
        saw_ok |= rc == 0;
    }
    assert_true(saw_oom);
    assert_true(saw_ok);
    assert_int_equal(temporaries_in(dir), 0);
    rover_model_destroy(c.model);
    free(path);
    test_rmdir(dir);
}

/* 8. Threads the system cannot create: the evaluation runs on fewer. */
struct eval_case {
    rover_model *model;
    rover_policy *policy;
    double mean;
};

static int eval_256_threads(void *arg) {
    struct eval_case *c = arg;
    rover_summary s;
    int rc = rover_evaluate(c->model, c->policy, 20000, 3, 256, &s, NULL, 0);
    if (rc == ROVER_E_NO_MEMORY) return 2;
    if (rc != ROVER_OK) return 3;
    return s.mean == c->mean ? 0 : 4;
}

static void threads_fall_back_under_limit(void **state) {
    (void)state;
    if (TEST_SANITIZED) skip();
    struct eval_case c = {NULL, NULL, 0.0};
    CHECK_OK(rover_model_create(&c.model));
    CHECK_OK(rover_policy_create_threshold(&c.policy, 3));
    rover_summary s;
    CHECK_OK(rover_evaluate(c.model, c.policy, 20000, 3, 1, &s, NULL, 0));
    c.mean = s.mean;
    /* 256 threads of 8 MiB stacks do not fit in +100 MiB: thread creation
     * fails part-way (EAGAIN), which was ROVER_E_INTERNAL. */
    int rc = run_with_memory_limit((size_t)100 << 20, eval_256_threads, &c);
    assert_int_equal(rc, 0);
    rover_policy_destroy(c.policy);
    rover_model_destroy(c.model);
}

/* ------------------------------------------------------------------------ */
/* 1 (memory bounded by the input) and duplicate keys                       */

static void refuses_container_heavy_documents(void **state) {
    (void)state;
    const char *shapes[] = {"[{},{},{}", "[[],[],[]", "[[0],[0],[0]", "[{\"a\":[]},{\"a\":[]}"};
    for (size_t i = 0; i < sizeof shapes / sizeof shapes[0]; ++i) {
        /* a few hundred containers, well under any size limit */
        char text[8192];
        size_t n = 0;
        text[n++] = '[';
        const char *unit = shapes[i] + 1;
        size_t ulen = strchr(unit, ',') - unit;
        for (int k = 0; k < 300; ++k) {
            if (k) text[n++] = ',';
            memcpy(text + n, unit, ulen);
            n += ulen;
        }
        text[n++] = ']';
        rover_model *m = NULL;
        EXPECT_ERROR(rover_model_create_from_json(&m, text, n), ROVER_E_PARSE, "more arrays and objects than values");
        assert_null(m);
    }
    /* pairs, the shape of a learner's q and visits, are not refused by it */
    rover_model *m = NULL;
    EXPECT_ERROR(rover_model_create_from_json(&m, "[[0,0],[1,1],[2,2],[3,3]]", 25), ROVER_E_PARSE, "object");
}

static void refuses_too_many_members(void **state) {
    (void)state;
    size_t cap = 5000 * 12 + 16, n = 0;
    char *text = malloc(cap);
    assert_non_null(text);
    text[n++] = '{';
    for (int k = 0; k < 5000; ++k) n += (size_t)snprintf(text + n, cap - n, "%s\"k%d\":0", k ? "," : "", k);
    text[n++] = '}';
    rover_model *m = NULL;
    EXPECT_ERROR(rover_model_create_from_json(&m, text, n), ROVER_E_PARSE, "object members");
    free(text);
}

static void refuses_duplicate_keys(void **state) {
    (void)state;
    rover_model *m = NULL;
    const char *p = "{\"day_length\": 12, \"day_length\": 13}";
    EXPECT_ERROR(rover_model_create_from_json(&m, p, strlen(p)), ROVER_E_PARSE, "duplicate key \"day_length\"");
    assert_null(m);
    const char *q = "{\"format\": \"rover-mdp/params\", \"format\": \"rover-mdp/params\"}";
    EXPECT_ERROR(rover_model_create_from_json(&m, q, strlen(q)), ROVER_E_PARSE, "duplicate key \"format\"");

    /* in a policy file, nested */
    char dir[512];
    test_mkdtemp(dir, sizeof dir);
    char *path = join(dir, "dup.json");
    rover_model *model = NULL;
    CHECK_OK(rover_model_create(&model));
    rover_policy *pol = NULL;
    CHECK_OK(rover_policy_create_threshold(&pol, 3));
    CHECK_OK(rover_policy_save(pol, model, path));
    rover_policy_destroy(pol);
    size_t len = 0;
    char *text = test_read_file(path, &len);
    char *brace = strrchr(text, '}');
    assert_non_null(brace);
    char edited[4096];
    snprintf(edited, sizeof edited, "%.*s, \"threshold\": 4}\n", (int)(brace - text), text);
    free(text);
    test_write_text(path, edited);
    pol = NULL;
    EXPECT_ERROR(rover_policy_load(&pol, model, path, 0), ROVER_E_PARSE, "duplicate key \"threshold\"");
    assert_null(pol);
    rover_model_destroy(model);
    free(path);
    test_rmdir(dir);
}

/* ------------------------------------------------------------------------ */
/* 2 and 4: what a save may replace, and its temporary                      */

typedef int (*save_fn)(const char *path, void *ctx);

static int save_model(const char *path, void *ctx) { return rover_model_save(ctx, path); }

struct pm {
    rover_policy *p;
    rover_model *m;
};
static int save_policy(const char *path, void *ctx) {
    struct pm *x = ctx;
    return rover_policy_save(x->p, x->m, path);
}
static int save_learner(const char *path, void *ctx) { return rover_learner_save(ctx, path); }

static void check_savers(void (*check)(const char *what, save_fn save, void *ctx, const char *dir)) {
    char dir[512];
    test_mkdtemp(dir, sizeof dir);
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    struct pm x = {NULL, m};
    CHECK_OK(rover_policy_create_threshold(&x.p, 3));
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 1));
    check("rover_model_save", save_model, m, dir);
    check("rover_policy_save", save_policy, &x, dir);
    check("rover_learner_save", save_learner, l, dir);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_policy_destroy(x.p);
    rover_model_destroy(m);
    test_rmdir(dir);
}

static void check_special_destinations(const char *what, save_fn save, void *ctx, const char *dir) {
    (void)what;
    struct stat st;
    /* a FIFO stays a FIFO */
    char *fifo = join(dir, "fifo");
    assert_int_equal(mkfifo(fifo, 0600), 0);
    EXPECT_ERROR(save(fifo, ctx), ROVER_E_IO, "is a FIFO");
    expect_printable_message();
    assert_int_equal(lstat(fifo, &st), 0);
    assert_true(S_ISFIFO(st.st_mode));
    unlink(fifo);
    free(fifo);
    /* a symlink to a character device: neither followed nor replaced */
    char *link = join(dir, "null-link");
    assert_int_equal(symlink("/dev/null", link), 0);
    EXPECT_ERROR(save(link, ctx), ROVER_E_IO, "symlink to a character device");
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    assert_int_equal(stat("/dev/null", &st), 0);
    assert_true(S_ISCHR(st.st_mode));
    unlink(link);
    free(link);
    /* a directory given as the file ("/tmp"): nothing created beside it */
    char *sub = join(dir, "sub");
    assert_int_equal(mkdir(sub, 0700), 0);
    int before = test_dir_entries(dir);
    EXPECT_ERROR(save(sub, ctx), ROVER_E_IO, "is a directory");
    assert_int_equal(test_dir_entries(dir), before);
    assert_int_equal(test_dir_entries(sub), 0);
    /* "dir/" names a directory */
    char slash[600];
    snprintf(slash, sizeof slash, "%s/", sub);
    EXPECT_ERROR(save(slash, ctx), ROVER_E_IO, "names a directory");
    assert_int_equal(test_dir_entries(sub), 0);
    rmdir(sub);
    free(sub);
    /* the empty path */
    EXPECT_ERROR(save("", ctx), ROVER_E_INVALID_ARGUMENT, "the path is empty");
    assert_null(strstr(rover_last_error(), ".tmp"));
    /* a symlink to a regular file is replaced by the file (as documented),
     * the file it pointed to is left alone */
    char *target = join(dir, "target");
    char *flink = join(dir, "file-link");
    test_write_text(target, "old");
    assert_int_equal(symlink("target", flink), 0);
    CHECK_OK(save(flink, ctx));
    assert_int_equal(lstat(flink, &st), 0);
    assert_true(S_ISREG(st.st_mode));
    size_t n = 0;
    char *old = test_read_file(target, &n);
    assert_string_equal(old, "old");
    free(old);
    unlink(flink);
    unlink(target);
    free(flink);
    free(target);
    assert_int_equal(temporaries_in(dir), 0);
}

static void saves_refuse_special_destinations(void **state) {
    (void)state;
    check_savers(check_special_destinations);
}

static void check_long_names(const char *what, save_fn save, void *ctx, const char *dir) {
    (void)what;
    /* 250 and 255 (NAME_MAX) bytes: legal names, and their temporaries fit */
    size_t lens[] = {250, 255};
    for (size_t i = 0; i < 2; ++i) {
        char name[256];
        memset(name, 'a' + (int)i, lens[i]);
        name[lens[i]] = '\0';
        char *path = join(dir, name);
        CHECK_OK(save(path, ctx));
        struct stat st;
        assert_int_equal(stat(path, &st), 0);
        assert_true(S_ISREG(st.st_mode));
        unlink(path);
        free(path);
    }
    /* 256 bytes: refused with a message saying why */
    char name[257];
    memset(name, 'c', 256);
    name[256] = '\0';
    char *path = join(dir, name);
    EXPECT_ERROR(save(path, ctx), ROVER_E_IO, "longer than 255 bytes");
    free(path);
    assert_int_equal(temporaries_in(dir), 0);
}

static void saves_long_names(void **state) {
    (void)state;
    check_savers(check_long_names);
}

/* The temporary lives in the destination's directory under the documented
 * prefix (found by the kill below: a child stopped mid-write leaves it). */
static void temporary_is_beside_and_findable(void **state) {
    (void)state;
    char dir[512];
    test_mkdtemp(dir, sizeof dir);
    char *sub = join(dir, "d");
    assert_int_equal(mkdir(sub, 0700), 0);
    char *path = join(sub, "model.json");
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        struct rlimit lim = {16, 16};
        setrlimit(RLIMIT_FSIZE, &lim);
        signal(SIGXFSZ, SIG_DFL);
        rover_model_save(m, path);
        _exit(0);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    assert_true(WIFSIGNALED(status) && WTERMSIG(status) == SIGXFSZ);
    assert_int_equal(temporaries_in(sub), 1);
    assert_int_equal(test_dir_entries(sub), 1); /* no destination, no other file */
    assert_int_equal(temporaries_in(dir), 0);   /* nothing in the parent */
    /* and a later save is not disturbed by it */
    CHECK_OK(rover_model_save(m, path));
    assert_int_equal(test_dir_entries(sub), 2);
    rover_model_destroy(m);
    test_rmdir(sub);
    free(sub);
    free(path);
    test_rmdir(dir);
}

/* ------------------------------------------------------------------------ */
/* 3 and 6: names are bytes, messages escape them                           */

static void messages_escape_names_and_values(void **state) {
    (void)state;
    rover_model *m = NULL;
    /* a key that is a terminal escape sequence */
    const char *p = "{\"\\u001b]0;PWNED\\u0007\": 1}";
    EXPECT_ERROR(rover_model_create_from_json(&m, p, strlen(p)), ROVER_E_PARSE, "unknown parameter \"\\x1b]0;PWNED\\x07\"");
    expect_printable_message();
    /* a key that is not UTF-8, raw in the document */
    const char q[] = "{\"bad\xff\": 1}";
    EXPECT_ERROR(rover_model_create_from_json(&m, q, sizeof q - 1), ROVER_E_PARSE, "");
    expect_printable_message();

    char dir[512];
    test_mkdtemp(dir, sizeof dir);
    /* a file name with ESC and a byte that is not UTF-8 */
    char *missing = join(dir, "no\x1b[31m\xff.json");
    EXPECT_ERROR(rover_model_create_from_file(&m, missing), ROVER_E_IO, "no\\x1b[31m\\xff.json");
    expect_printable_message();
    free(missing);

    /* a policy file whose format and kind values hold escape sequences */
    char *path = join(dir, "policy.json");
    rover_model *model = NULL;
    CHECK_OK(rover_model_create(&model));
    rover_policy *pol = NULL;
    test_write_text(path, "{\"format\": \"\\u001b[2J\\u009b\", \"version\": 1}");
    EXPECT_ERROR(rover_policy_load(&pol, model, path, 0), ROVER_E_PARSE, "\\x1b[2J\\xc2\\x9b");
    expect_printable_message();
    test_write_text(path, "{\"format\": \"rover-mdp/policy\", \"version\": 1, \"kind\": \"\\u001b]0;x\\u0007\"}");
    EXPECT_ERROR(rover_policy_load(&pol, model, path, 0), ROVER_E_PARSE, "\\x1b]0;x\\x07");
    expect_printable_message();
    /* the save of a name with such bytes works and its errors escape it */
    char *odd = join(dir, "bad\xff\x1b.json");
    CHECK_OK(rover_model_save(model, odd));
    rover_model *back = NULL;
    CHECK_OK(rover_model_create_from_file(&back, odd));
    rover_model_destroy(back);
    char *odd_dir = join(odd, "x.json"); /* a file used as a directory */
    EXPECT_ERROR(rover_model_save(model, odd_dir), ROVER_E_IO, "bad\\xff\\x1b.json");
    expect_printable_message();
    free(odd_dir);
    unlink(odd);
    free(odd);
    rover_model_destroy(model);
    free(path);
    test_rmdir(dir);
}

/* ------------------------------------------------------------------------ */
/* 9 and 10: counters, fields, messages                                     */

/* Writes the learner file at path again with every visit count at max. */
static void set_all_visits(const char *path, const char *value) {
    size_t len = 0;
    char *text = test_read_file(path, &len);
    char *v = strstr(text, "\"visits\"");
    char *c = strstr(text, "\"choices\"");
    assert_non_null(v);
    assert_non_null(c);
    size_t cap = len * 24 + 64, n = 0;
    char *out = malloc(cap);
    assert_non_null(out);
    memcpy(out, text, (size_t)(v - text));
    n = (size_t)(v - text);
    for (char *s = v; s < c; ++s) {
        if (*s >= '0' && *s <= '9') {
            while (s + 1 < c && s[1] >= '0' && s[1] <= '9') ++s;
            n += (size_t)snprintf(out + n, cap - n, "%s", value);
        } else {
            out[n++] = *s;
        }
    }
    memcpy(out + n, c, len - (size_t)(c - text));
    n += len - (size_t)(c - text);
    test_write_file(path, out, n);
    free(out);
    free(text);
}

static void visits_saturate(void **state) {
    (void)state;
    char dir[512];
    test_mkdtemp(dir, sizeof dir);
    char *path = join(dir, "learner.json");
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 1, 1, 1, 1));
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 1));
    CHECK_OK(rover_learner_save(l, path));
    rover_learner_destroy(l);
    set_all_visits(path, "18446744073709551615");
    l = NULL;
    CHECK_OK(rover_learner_load(&l, m, path, 0));
    CHECK_OK(rover_learner_run(l, 3));
    uint64_t visits[20];
    CHECK_OK(rover_learner_visits(l, visits, 20));
    for (int i = 0; i < 20; ++i) assert_true(visits[i] == UINT64_MAX);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
    free(path);
    test_rmdir(dir);
}

static void learner_choices_checked(void **state) {
    (void)state;
    char dir[512];
    test_mkdtemp(dir, sizeof dir);
    char *path = join(dir, "learner.json");
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 1, 1, 1, 1));
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 1));
    CHECK_OK(rover_learner_run(l, 200));
    CHECK_OK(rover_learner_save(l, path));
    rover_learner_destroy(l);
    /* flip the first choice */
    size_t len = 0;
    char *text = test_read_file(path, &len);
    char *c = strstr(text, "\"choices\"");
    assert_non_null(c);
    char *d = strpbrk(c, "01");
    assert_non_null(d);
    *d = *d == '0' ? '1' : '0';
    test_write_file(path, text, len);
    free(text);
    l = NULL;
    EXPECT_ERROR(rover_learner_load(&l, m, path, 0), ROVER_E_PARSE, "disagrees with q");
    assert_null(l);
    rover_policy *p = NULL;
    EXPECT_ERROR(rover_policy_load(&p, m, path, 0), ROVER_E_PARSE, "choices[0]");
    assert_null(p);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
    free(path);
    test_rmdir(dir);
}

static void welch_zero_variance_message(void **state) {
    (void)state;
    rover_summary a = {100, 0.0, 0.0, 0.0, 0.0, 0.0}, b = {100, 0.0, 0.0, 0.0, 0.0, 0.0};
    rover_ttest_result r;
    EXPECT_ERROR(rover_ttest_summary(&a, &b, ROVER_TTEST_WELCH, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "zero variance");
    assert_null(strstr(rover_last_error(), "overflow"));
    EXPECT_ERROR(rover_ttest_summary(&a, &b, ROVER_TTEST_STUDENT, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "zero variance");
    /* the overflow message stays for a real overflow */
    rover_summary big = {100, 0.0, 1e300, 0.0, 0.0, 0.0};
    EXPECT_ERROR(rover_ttest_summary(&big, &big, ROVER_TTEST_WELCH, 0.95, &r), ROVER_E_INVALID_ARGUMENT, "overflow");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(oom_parse_any_limit),
        cmocka_unit_test(oom_learner_load_any_limit),
        cmocka_unit_test(oom_learner_save_any_limit),
        cmocka_unit_test(threads_fall_back_under_limit),
        cmocka_unit_test(refuses_container_heavy_documents),
        cmocka_unit_test(refuses_too_many_members),
        cmocka_unit_test(refuses_duplicate_keys),
        cmocka_unit_test(saves_refuse_special_destinations),
        cmocka_unit_test(saves_long_names),
        cmocka_unit_test(temporary_is_beside_and_findable),
        cmocka_unit_test(messages_escape_names_and_values),
        cmocka_unit_test(visits_saturate),
        cmocka_unit_test(learner_choices_checked),
        cmocka_unit_test(welch_zero_variance_message),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
