/*
 * Shared helpers of the C test suites (cmocka). Every suite includes this
 * file first: it sets the POSIX feature level before any system header.
 *
 * The central helper is the *explicit test model*: a parameter set in which
 * every parameter is named with a value chosen so that the rules of the
 * simulator can be checked by hand (binary-exact durations and energies,
 * probabilities 0 or 1). Tests never depend on the library's default values
 * unless their meaning is "the defaults reproduce the paper".
 */
#ifndef ROVER_TEST_COMMON_H
#define ROVER_TEST_COMMON_H

#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include <rover-mdp/rover.h>

#define TEST_PI 3.14159265358979323846

/* ------------------------------------------------------------------------ */
/* Status assertions that print the status name and the library's message.  */

#define EXPECT_STATUS(expr, expected)                                                                   \
    do {                                                                                                \
        int rc_ = (expr);                                                                               \
        int ex_ = (expected);                                                                           \
        if (rc_ != ex_) {                                                                               \
            print_error("%s:%d: %s\n  returned %s (%d), expected %s (%d)\n  rover_last_error(): %s\n", \
                        __FILE__, __LINE__, #expr, rover_status_name(rc_), rc_, rover_status_name(ex_), \
                        ex_, rover_last_error());                                                       \
            fail();                                                                                     \
        }                                                                                               \
    } while (0)

#define CHECK_OK(expr) EXPECT_STATUS(expr, ROVER_OK)

/* The last error contains the given substring. */
#define EXPECT_MESSAGE_HAS(substr)                                                                     \
    do {                                                                                               \
        const char *msg_ = rover_last_error();                                                         \
        if (msg_ == NULL) {                                                                            \
            print_error("%s:%d: rover_last_error() returned NULL\n", __FILE__, __LINE__);             \
            fail();                                                                                    \
        } else if (strstr(msg_, (substr)) == NULL) {                                                   \
            print_error("%s:%d: rover_last_error() = \"%s\"\n  does not contain \"%s\"\n", __FILE__, \
                        __LINE__, msg_, (substr));                                                     \
            fail();                                                                                    \
        }                                                                                              \
    } while (0)

/* A failing call: status, and a message naming something (function, argument, field). */
#define EXPECT_ERROR(expr, expected, substr)   \
    do {                                       \
        rover_clear_error();                   \
        EXPECT_STATUS(expr, expected);         \
        EXPECT_MESSAGE_HAS(substr);            \
    } while (0)

/* Exact double equality, reported with 17 significant digits. */
#define CHECK_DBL_EQ(a, b)                                                                              \
    do {                                                                                                \
        double a_ = (a), b_ = (b);                                                                      \
        if (!(a_ == b_)) {                                                                              \
            print_error("%s:%d: %s == %s failed: %.17g != %.17g\n", __FILE__, __LINE__, #a, #b, a_, b_); \
            fail();                                                                                     \
        }                                                                                               \
    } while (0)

/* |a - b| <= tol. */
#define CHECK_NEAR(a, b, tol)                                                                       \
    do {                                                                                            \
        double a_ = (a), b_ = (b), t_ = (tol);                                                      \
        if (!(fabs(a_ - b_) <= t_)) {                                                               \
            print_error("%s:%d: |%s - %s| <= %s failed: %.17g vs %.17g (diff %.3g, tol %.3g)\n",     \
                        __FILE__, __LINE__, #a, #b, #tol, a_, b_, fabs(a_ - b_), t_);               \
            fail();                                                                                 \
        }                                                                                           \
    } while (0)

/* Relative closeness for values that are computed along different paths. */
#define CHECK_REL(a, b, rel)                                                                     \
    do {                                                                                         \
        double ra_ = (a), rb_ = (b);                                                             \
        double scale_ = fmax(1.0, fmax(fabs(ra_), fabs(rb_)));                                   \
        CHECK_NEAR(ra_, rb_, (rel) * scale_);                                                    \
    } while (0)

/* Purely relative closeness: |a - b| <= rel * max(|a|, |b|) (for small p-values). */
#define CHECK_RELATIVE(a, b, rel)                                  \
    do {                                                           \
        double xa_ = (a), xb_ = (b);                               \
        CHECK_NEAR(xa_, xb_, (rel) * fmax(fabs(xa_), fabs(xb_)));  \
    } while (0)

/* ------------------------------------------------------------------------ */
/* The explicit test model.                                                  */

typedef struct test_kv {
    const char *name;
    double value;
} test_kv;

/*
 * Every parameter, with hand-checkable values:
 *  - day of 12 h: the solar window is time remaining in [4, 8];
 *  - picture 0.5 h, 1 Ah, always fills one unit of storage;
 *  - spectrometer 1 h, 2 Ah, always succeeds;
 *  - wait 0.25 h, recharging 0.5 Ah/h outside the window (+0.125 Ah a wait);
 *  - traverse exactly 1 h at 1 Ah/h;
 *  - f(pictures, spectrometer) = distinct values so that each reward names
 *    the combination that produced it: f00 0.5, f10 1, f20 2, f01 4, f11 8, f21 16;
 *  - the day starts at an easy site of importance 5.
 * All values are exact in binary, so the expected states are exact.
 */
static const test_kv TEST_BASE[] = {
    {"day_length", 12.0},
    {"battery_capacity", 10.0},
    {"battery_initial", 10.0},
    {"storage_capacity", 4.0},
    {"picture_time_min", 0.5},
    {"picture_time_max", 0.5},
    {"picture_energy", 1.0},
    {"picture_storage_probability", 1.0},
    {"spectrometer_time_min", 1.0},
    {"spectrometer_time_max", 1.0},
    {"spectrometer_energy", 2.0},
    {"spectrometer_success_easy", 1.0},
    {"spectrometer_success_medium", 1.0},
    {"spectrometer_success_hard", 1.0},
    {"wait_time", 0.25},
    {"wait_recharge_rate", 0.5},
    {"traverse_time_min", 1.0},
    {"traverse_time_max", 1.0},
    {"traverse_energy_rate", 1.0},
    {"reward_pictures0_spectrometer0", 0.5},
    {"reward_pictures1_spectrometer0", 1.0},
    {"reward_pictures2_spectrometer0", 2.0},
    {"reward_pictures0_spectrometer1", 4.0},
    {"reward_pictures1_spectrometer1", 8.0},
    {"reward_pictures2_spectrometer1", 16.0},
    {"start_importance", 5.0},
    {"start_difficulty", 0.0},
    {"investigate_max_spectrometer_runs", 0.0},
    /* The model variants (docs/model.md, "Variants"), at their defaults: off. */
    {"candidate_sites", 1.0},
    {"candidate_importance_correlation", 0.0},
    {"hidden_difficulty", 0.0},
    {"difficulty_indication_accuracy", 0.6},
};
#define TEST_BASE_COUNT (sizeof TEST_BASE / sizeof TEST_BASE[0])

/* Base value of a parameter of the explicit model (aborts the test if unknown). */
static inline double test_base_value(const char *name) {
    for (size_t i = 0; i < TEST_BASE_COUNT; ++i) {
        if (strcmp(TEST_BASE[i].name, name) == 0) return TEST_BASE[i].value;
    }
    print_error("test_base_value: unknown parameter %s\n", name);
    fail();
    return NAN;
}

/*
 * The explicit model with some values replaced. The whole set is built as one
 * JSON document so that it is validated at once (setting values one by one
 * could pass through an inconsistent intermediate set).
 */
static inline rover_model *test_model_kv_impl(const test_kv *over, size_t n, int must) {
    char doc[8192];
    size_t pos = 0;
    pos += (size_t)snprintf(doc + pos, sizeof doc - pos, "{\"format\": \"rover-mdp/params\", \"version\": 1");
    for (size_t i = 0; i < TEST_BASE_COUNT; ++i) {
        double v = TEST_BASE[i].value;
        for (size_t j = 0; j < n; ++j) {
            if (strcmp(over[j].name, TEST_BASE[i].name) == 0) v = over[j].value;
        }
        pos += (size_t)snprintf(doc + pos, sizeof doc - pos, ",\n \"%s\": %.17g", TEST_BASE[i].name, v);
    }
    for (size_t j = 0; j < n; ++j) {
        int known = 0;
        for (size_t i = 0; i < TEST_BASE_COUNT; ++i) known |= strcmp(over[j].name, TEST_BASE[i].name) == 0;
        if (!known) {
            print_error("test_model_kv: unknown parameter %s\n", over[j].name);
            fail();
        }
    }
    pos += (size_t)snprintf(doc + pos, sizeof doc - pos, "}\n");
    assert_true(pos < sizeof doc);
    rover_model *m = NULL;
    int rc = rover_model_create_from_json(&m, doc, pos);
    if (rc != ROVER_OK) {
        if (!must) return NULL;
        print_error("test_model_kv: %s: %s\n%s", rover_status_name(rc), rover_last_error(), doc);
        fail();
    }
    return m;
}

static inline rover_model *test_model_kv(const test_kv *over, size_t n) { return test_model_kv_impl(over, n, 1); }

/* As test_model_kv(), but NULL when the library refuses the set. */
static inline rover_model *test_model_kv_try(const test_kv *over, size_t n) { return test_model_kv_impl(over, n, 0); }

static inline rover_model *test_model(void) { return test_model_kv(NULL, 0); }

/* TEST_MODEL({"name", value}, ...): the explicit model with overrides. */
#define TEST_MODEL(...) \
    test_model_kv((const test_kv[]){__VA_ARGS__}, sizeof((const test_kv[]){__VA_ARGS__}) / sizeof(test_kv))

/* ------------------------------------------------------------------------ */
/* Simulator helpers.                                                        */

typedef struct test_obs {
    double v[ROVER_OBS_SIZE];
} test_obs;

static inline test_obs test_observe(const rover_sim *sim) {
    test_obs o;
    CHECK_OK(rover_sim_observe(sim, o.v, ROVER_OBS_SIZE));
    return o;
}

/* Checks the whole observation. */
#define CHECK_OBS(sim, time, battery, storage, difficulty, importance, pictures, spectrometer) \
    do {                                                                                       \
        test_obs o_ = test_observe(sim);                                                       \
        CHECK_DBL_EQ(o_.v[ROVER_OBS_TIME], (time));                                            \
        CHECK_DBL_EQ(o_.v[ROVER_OBS_BATTERY], (battery));                                      \
        CHECK_DBL_EQ(o_.v[ROVER_OBS_STORAGE], (storage));                                      \
        CHECK_DBL_EQ(o_.v[ROVER_OBS_DIFFICULTY], (difficulty));                                \
        CHECK_DBL_EQ(o_.v[ROVER_OBS_IMPORTANCE], (importance));                                \
        CHECK_DBL_EQ(o_.v[ROVER_OBS_PICTURES], (pictures));                                    \
        CHECK_DBL_EQ(o_.v[ROVER_OBS_SPECTROMETER], (spectrometer));                            \
    } while (0)

static inline double test_obs_get(const rover_sim *sim, int index) { return test_observe(sim).v[index]; }

static inline int test_is_done(const rover_sim *sim) {
    int d = -1;
    CHECK_OK(rover_sim_is_done(sim, &d));
    return d;
}

/* One primitive step that must succeed; returns its reward. */
static inline double test_step(rover_sim *sim, int action, int expect_done) {
    double r = NAN;
    int d = -1;
    CHECK_OK(rover_sim_step(sim, action, &r, &d));
    if (expect_done >= 0) assert_int_equal(d, expect_done);
    return r;
}

/* Deterministic small PRNG for test data (xorshift64*). */
static inline uint64_t test_rand(uint64_t *state) {
    uint64_t x = *state;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    *state = x;
    return x * 0x2545F4914F6CDD1DULL;
}

static inline double test_uniform(uint64_t *state) { return (double)(test_rand(state) >> 11) * (1.0 / 9007199254740992.0); }

/* ------------------------------------------------------------------------ */
/* Files.                                                                    */

/* A fresh empty directory for one test (under $ROVER_TEST_TMPDIR, $TMPDIR or /tmp). */
static inline void test_mkdtemp(char *buf, size_t cap) {
    const char *base = getenv("ROVER_TEST_TMPDIR");
    if (!base || !*base) base = getenv("TMPDIR");
    if (!base || !*base) base = "/tmp";
    mkdir(base, 0777); /* may already exist */
    int n = snprintf(buf, cap, "%s/rover-ctest-XXXXXX", base);
    assert_true(n > 0 && (size_t)n < cap);
    if (!mkdtemp(buf)) {
        print_error("mkdtemp(%s): %s\n", buf, strerror(errno));
        fail();
    }
}

/* Number of entries in a directory other than . and .. */
static inline int test_dir_entries(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) ++n;
    }
    closedir(d);
    return n;
}

/* Removes the files of a test directory, then the directory. */
static inline void test_rmdir(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    char path[4096];
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
        int n = snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (n < 0 || (size_t)n >= sizeof path) continue; /* a truncated name would remove another file */
        if (unlink(path) != 0) rmdir(path);
    }
    closedir(d);
    rmdir(dir);
}

static inline void test_write_file(const char *path, const void *data, size_t len) {
    FILE *f = fopen(path, "wb");
    if (!f) {
        print_error("fopen(%s): %s\n", path, strerror(errno));
        fail();
    }
    assert_int_equal(fwrite(data, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
}

static inline void test_write_text(const char *path, const char *text) { test_write_file(path, text, strlen(text)); }

/* Whole file as a NUL-terminated malloc'ed string; *len_out gets its length. */
static inline char *test_read_file(const char *path, size_t *len_out) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        print_error("fopen(%s): %s\n", path, strerror(errno));
        fail();
    }
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    assert_non_null(buf);
    size_t n;
    while ((n = fread(buf + len, 1, cap - len - 1, f)) > 0) {
        len += n;
        if (cap - len - 1 == 0) {
            cap *= 2;
            buf = realloc(buf, cap);
            assert_non_null(buf);
        }
    }
    fclose(f);
    buf[len] = '\0';
    if (len_out) *len_out = len;
    return buf;
}

/*
 * Runs fn(arg) with the process's file size limit lowered to `limit` bytes
 * (SIGXFSZ ignored, so an oversized write fails with EFBIG): a way to make
 * a save fail half-way through writing. Returns fn's status.
 */
static inline int test_with_file_size_limit(rlim_t limit, int (*fn)(void *), void *arg) {
    struct rlimit old;
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
    struct rlimit low = old;
    low.rlim_cur = limit;
    void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &low), 0);
    int rc = fn(arg);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &old), 0);
    signal(SIGXFSZ, old_handler);
    return rc;
}

/* The model's JSON dump, malloc'ed. */
static inline char *test_model_json(const rover_model *m) {
    size_t need = 0;
    CHECK_OK(rover_model_to_json(m, NULL, 0, &need));
    char *buf = malloc(need);
    assert_non_null(buf);
    CHECK_OK(rover_model_to_json(m, buf, need, NULL));
    return buf;
}

static inline uint64_t test_fingerprint(const rover_model *m) {
    uint64_t fp = 0;
    CHECK_OK(rover_model_fingerprint(m, &fp));
    return fp;
}

/* Runs the cmocka group and returns its status (0 when all passed). */
#define TEST_MAIN(tests) \
    int main(void) { return cmocka_run_group_tests(tests, NULL, NULL); }

#endif /* ROVER_TEST_COMMON_H */
