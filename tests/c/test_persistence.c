/*
 * Policy and learner files: exact round trips, and refusal of every kind of
 * corrupt file with the right status, a message naming the field, and the
 * output pointer untouched.
 *
 * Corrupt files are built from a template document (checked to load when
 * left intact) with one field replaced, so each case tests one defect.
 */
#include "test_common.h"

#include <float.h>

static char g_dir[4096];
static char g_path[4300];

static int setup(void **state) {
    (void)state;
    test_mkdtemp(g_dir, sizeof g_dir);
    snprintf(g_path, sizeof g_path, "%s/file.json", g_dir);
    return 0;
}

static int teardown(void **state) {
    (void)state;
    test_rmdir(g_dir);
    return 0;
}

static const char *file_in_dir(const char *name) {
    static char buf[4400];
    snprintf(buf, sizeof buf, "%s/%s", g_dir, name);
    return buf;
}

static void fingerprint_hex(const rover_model *m, char out[17]) {
    snprintf(out, 17, "%016llx", (unsigned long long)test_fingerprint(m));
}

/* ------------------------------------------------------------------------ */
/* Document templates. Each field is raw JSON text; OMIT leaves the key out. */

#define OMIT "<omit>"

typedef struct doc_fields {
    const char *format, *version, *fingerprint, *kind, *threshold, *abstraction, *choices;
    const char *settings, *seed, *episodes, *q, *visits;
} doc_fields;

typedef struct text {
    char *s;
    size_t len, cap;
} text;

static void put(text *t, const char *fmt, ...) {
    va_list ap;
    for (;;) {
        va_start(ap, fmt);
        int n = vsnprintf(t->s + t->len, t->cap - t->len, fmt, ap);
        va_end(ap);
        assert_true(n >= 0);
        if ((size_t)n < t->cap - t->len) {
            t->len += (size_t)n;
            return;
        }
        t->cap = 2 * t->cap + (size_t)n + 1;
        t->s = realloc(t->s, t->cap);
        assert_non_null(t->s);
    }
}

static void field(text *t, int *first, const char *key, const char *value) {
    if (!value || strcmp(value, OMIT) == 0) return;
    put(t, "%s\"%s\": %s", *first ? "" : ",\n ", key, value);
    *first = 0;
}

static char *build(const doc_fields *f) {
    text t = {malloc(1024), 0, 1024};
    int first = 1;
    put(&t, "{");
    field(&t, &first, "format", f->format);
    field(&t, &first, "version", f->version);
    field(&t, &first, "model_fingerprint", f->fingerprint);
    field(&t, &first, "kind", f->kind);
    field(&t, &first, "threshold", f->threshold);
    field(&t, &first, "abstraction", f->abstraction);
    field(&t, &first, "settings", f->settings);
    field(&t, &first, "seed", f->seed);
    field(&t, &first, "episodes", f->episodes);
    field(&t, &first, "q", f->q);
    field(&t, &first, "visits", f->visits);
    field(&t, &first, "choices", f->choices);
    put(&t, "}\n");
    return t.s;
}

/* The abstraction object of the explicit model (day 12, battery 10, storage 4). */
static char *abstraction_json(const char *tb, const char *bb, const char *sb, const char *db, const char *day,
                              const char *cap, const char *sto) {
    text t = {malloc(256), 0, 256};
    put(&t, "{\"time_bins\": %s, \"battery_bins\": %s, \"storage_bins\": %s, \"difficulty_bins\": %s, "
            "\"day_length\": %s, \"battery_capacity\": %s, \"storage_capacity\": %s}",
        tb, bb, sb, db, day, cap, sto);
    return t.s;
}

static char *default_abstraction(void) { return abstraction_json("6", "1", "1", "1", "12", "10", "4"); }

/* n values (or pairs) as a JSON array; `special` replaces element `at`. */
static char *array_json(size_t n, const char *elem, size_t at, const char *special) {
    text t = {malloc(16), 0, 16};
    put(&t, "[");
    for (size_t i = 0; i < n; ++i) put(&t, "%s%s", i ? ", " : "", i == at && special ? special : elem);
    put(&t, "]");
    return t.s;
}

/* A valid tabular policy document for the explicit model, with its fingerprint. */
typedef struct policy_doc {
    char fp[32];
    char *abs, *choices;
    doc_fields f;
} policy_doc;

static void policy_doc_init(policy_doc *d, const rover_model *m) {
    char hex[17];
    fingerprint_hex(m, hex);
    snprintf(d->fp, sizeof d->fp, "\"%s\"", hex);
    d->abs = default_abstraction();
    d->choices = array_json(60, "1", (size_t)-1, NULL);
    doc_fields f = {"\"rover-mdp/policy\"", "1", d->fp, "\"tabular\"", OMIT, d->abs, d->choices,
                    OMIT, OMIT, OMIT, OMIT, OMIT};
    d->f = f;
}

static void policy_doc_free(policy_doc *d) {
    free(d->abs);
    free(d->choices);
}

typedef struct learner_doc {
    char fp[32];
    char *abs, *q, *visits, *choices;
    doc_fields f;
} learner_doc;

static void learner_doc_init(learner_doc *d, const rover_model *m) {
    char hex[17];
    fingerprint_hex(m, hex);
    snprintf(d->fp, sizeof d->fp, "\"%s\"", hex);
    d->abs = default_abstraction();
    d->q = array_json(60, "[0.5, 1.5]", (size_t)-1, NULL);
    d->visits = array_json(60, "[1, 2]", (size_t)-1, NULL);
    d->choices = array_json(60, "1", (size_t)-1, NULL);
    doc_fields f = {"\"rover-mdp/learner\"", "1", d->fp, OMIT, OMIT, d->abs, d->choices,
                    "{\"alpha\": 0.25, \"epsilon\": 0.125, \"initial_q\": 0.5}", "7", "10", d->q, d->visits};
    d->f = f;
}

static void learner_doc_free(learner_doc *d) {
    free(d->abs);
    free(d->q);
    free(d->visits);
    free(d->choices);
}

/* Loading must fail with `status`, the message naming `what`, `out` untouched. */
static void policy_load_fails(const rover_model *m, const char *path, uint32_t flags, int status, const char *what) {
    rover_policy *out = (rover_policy *)&out;
    EXPECT_ERROR(rover_policy_load(&out, m, path, flags), status, what);
    EXPECT_MESSAGE_HAS("rover_policy_load");
    assert_true(out == (rover_policy *)&out);
}

static void learner_load_fails(const rover_model *m, const char *path, uint32_t flags, int status, const char *what) {
    rover_learner *out = (rover_learner *)&out;
    EXPECT_ERROR(rover_learner_load(&out, m, path, flags), status, what);
    EXPECT_MESSAGE_HAS("rover_learner_load");
    assert_true(out == (rover_learner *)&out);
}

static void policy_doc_fails(const rover_model *m, const doc_fields *f, int status, const char *what) {
    char *doc = build(f);
    test_write_text(g_path, doc);
    free(doc);
    policy_load_fails(m, g_path, 0, status, what);
}

static void learner_doc_fails(const rover_model *m, const doc_fields *f, int status, const char *what) {
    char *doc = build(f);
    test_write_text(g_path, doc);
    free(doc);
    learner_load_fails(m, g_path, 0, status, what);
}

/* ------------------------------------------------------------------------ */
/* Round trips.                                                              */

static void threshold_round_trip(void **state) {
    (void)state;
    rover_model *m = test_model();
    for (int k = 0; k <= 10; ++k) {
        rover_policy *p = NULL, *back = (rover_policy *)&back;
        CHECK_OK(rover_policy_create_threshold(&p, k));
        CHECK_OK(rover_policy_save(p, m, g_path));
        CHECK_OK(rover_policy_load(&back, m, g_path, 0));
        int kind = -1;
        CHECK_OK(rover_policy_kind_get(back, &kind));
        assert_int_equal(kind, ROVER_POLICY_THRESHOLD);
        int32_t th = -1;
        CHECK_OK(rover_policy_thresholds(back, &th, 1, NULL));
        assert_int_equal(th, k);
        rover_policy_destroy(p);
        rover_policy_destroy(back);
    }
    assert_int_equal(test_dir_entries(g_dir), 1);
    rover_model_destroy(m);
}

static void tabular_round_trip(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 2, 5, 3)); /* 1800 states */
    size_t n = 0;
    CHECK_OK(rover_abstraction_state_count(a, &n));
    int32_t *table = malloc(n * sizeof *table), *back_table = malloc(n * sizeof *back_table);
    uint64_t rng = 4;
    for (size_t i = 0; i < n; ++i) table[i] = (int32_t)(test_rand(&rng) & 1);
    rover_policy *p = NULL, *back = NULL;
    CHECK_OK(rover_policy_create_tabular(&p, a, table, n));
    CHECK_OK(rover_policy_save(p, m, g_path));
    CHECK_OK(rover_policy_load(&back, m, g_path, 0));
    int kind = -1;
    CHECK_OK(rover_policy_kind_get(back, &kind));
    assert_int_equal(kind, ROVER_POLICY_TABULAR);
    size_t n2 = 0;
    CHECK_OK(rover_policy_state_count(back, &n2));
    assert_int_equal(n2, n);
    CHECK_OK(rover_policy_table(back, back_table, n));
    assert_memory_equal(table, back_table, n * sizeof *table);
    rover_abstraction *ba = NULL;
    CHECK_OK(rover_policy_abstraction(back, &ba));
    uint32_t bins[4];
    CHECK_OK(rover_abstraction_bins(ba, bins));
    assert_int_equal(bins[0], 6);
    assert_int_equal(bins[1], 2);
    assert_int_equal(bins[2], 5);
    assert_int_equal(bins[3], 3);
    rover_summary s1, s2;
    CHECK_OK(rover_evaluate(m, p, 300, 1, 1, &s1, NULL, 0));
    CHECK_OK(rover_evaluate(m, back, 300, 1, 1, &s2, NULL, 0));
    assert_memory_equal(&s1, &s2, sizeof s1);
    /* Saving again gives the same file. */
    size_t len1, len2;
    char *f1 = test_read_file(g_path, &len1);
    const char *other = file_in_dir("again.json");
    CHECK_OK(rover_policy_save(back, m, other));
    char *f2 = test_read_file(other, &len2);
    assert_int_equal(len1, len2);
    assert_memory_equal(f1, f2, len1);
    unlink(other);
    free(f1);
    free(f2);
    free(table);
    free(back_table);
    rover_abstraction_destroy(ba);
    rover_abstraction_destroy(a);
    rover_policy_destroy(p);
    rover_policy_destroy(back);
    rover_model_destroy(m);
}

static rover_model *stochastic_model(void) {
    return TEST_MODEL({"picture_time_min", 0.25}, {"picture_time_max", 0.75}, {"picture_storage_probability", 0.5},
                      {"spectrometer_time_min", 0.5}, {"spectrometer_time_max", 1.5},
                      {"spectrometer_success_easy", 0.8}, {"spectrometer_success_medium", 0.5},
                      {"spectrometer_success_hard", 0.2}, {"traverse_time_min", 0.25}, {"traverse_time_max", 1.0},
                      {"battery_initial", 6.0}, {"wait_recharge_rate", 1.0});
}

static void learner_round_trip(void **state) {
    (void)state;
    rover_model *m = stochastic_model();
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 3));
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 0xFEEDFACE12345678ULL));
    CHECK_OK(rover_learner_set(l, "initial_q", 0.75));
    CHECK_OK(rover_learner_set(l, "alpha", 0.2));
    CHECK_OK(rover_learner_set(l, "epsilon", 0.1));
    CHECK_OK(rover_learner_run(l, 300));
    double q[360];
    CHECK_OK(rover_learner_q(l, q, 360));
    /* Values whose text form is delicate. */
    q[0] = 1.0 / 3.0;
    q[1] = 5e-324;
    q[2] = -0.0;
    q[3] = DBL_MAX;
    q[4] = -1e-300;
    q[5] = 0.1 + 0.2;
    q[6] = -DBL_MAX;
    q[7] = nextafter(1.0, 2.0);
    CHECK_OK(rover_learner_set_q(l, q, 360));
    CHECK_OK(rover_learner_save(l, g_path));

    rover_learner *back = (rover_learner *)&back;
    CHECK_OK(rover_learner_load(&back, m, g_path, 0));
    double qb[360];
    uint64_t v[360], vb[360];
    CHECK_OK(rover_learner_q(back, qb, 360));
    assert_memory_equal(q, qb, sizeof q); /* bit for bit, -0.0 included */
    CHECK_OK(rover_learner_visits(l, v, 360));
    CHECK_OK(rover_learner_visits(back, vb, 360));
    assert_memory_equal(v, vb, sizeof v);
    uint64_t e1, e2;
    CHECK_OK(rover_learner_episodes(l, &e1));
    CHECK_OK(rover_learner_episodes(back, &e2));
    assert_int_equal(e1, 300);
    assert_int_equal(e2, 300);
    const char *names[] = {"alpha", "epsilon", "initial_q"};
    for (int i = 0; i < 3; ++i) {
        double x, y;
        CHECK_OK(rover_learner_get(l, names[i], &x));
        CHECK_OK(rover_learner_get(back, names[i], &y));
        CHECK_DBL_EQ(x, y);
    }
    size_t n1, n2;
    CHECK_OK(rover_learner_state_count(l, &n1));
    CHECK_OK(rover_learner_state_count(back, &n2));
    assert_int_equal(n1, n2);
    uint64_t seed = 0;
    CHECK_OK(rover_learner_seed(back, &seed));
    assert_true(seed == 0xFEEDFACE12345678ULL);
    rover_abstraction *ab = NULL;
    CHECK_OK(rover_learner_abstraction(back, &ab));
    uint32_t bins[4] = {0};
    CHECK_OK(rover_abstraction_bins(ab, bins));
    assert_int_equal(bins[0], 6);
    assert_int_equal(bins[1], 1);
    assert_int_equal(bins[2], 1);
    assert_int_equal(bins[3], 3);
    rover_abstraction_destroy(ab);
    /* Learning continues identically (same seed, same episode index). */
    CHECK_OK(rover_learner_run(l, 200));
    CHECK_OK(rover_learner_run(back, 200));
    CHECK_OK(rover_learner_q(l, q, 360));
    CHECK_OK(rover_learner_q(back, qb, 360));
    assert_memory_equal(q, qb, sizeof q);
    CHECK_OK(rover_learner_visits(l, v, 360));
    CHECK_OK(rover_learner_visits(back, vb, 360));
    assert_memory_equal(v, vb, sizeof v);

    /* A learner file loads as its greedy policy. */
    CHECK_OK(rover_learner_save(l, g_path));
    rover_policy *greedy = NULL, *loaded = (rover_policy *)&loaded;
    CHECK_OK(rover_learner_policy(l, &greedy));
    CHECK_OK(rover_policy_load(&loaded, m, g_path, 0));
    int kind = -1;
    CHECK_OK(rover_policy_kind_get(loaded, &kind));
    assert_int_equal(kind, ROVER_POLICY_TABULAR);
    int32_t t1[180], t2[180];
    CHECK_OK(rover_policy_table(greedy, t1, 180));
    CHECK_OK(rover_policy_table(loaded, t2, 180));
    assert_memory_equal(t1, t2, sizeof t1);
    /* But a policy file is not a learner. */
    CHECK_OK(rover_policy_save(greedy, m, g_path));
    learner_load_fails(m, g_path, 0, ROVER_E_PARSE, "format");

    rover_policy_destroy(greedy);
    rover_policy_destroy(loaded);
    rover_learner_destroy(l);
    rover_learner_destroy(back);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static int dummy_callback(const double *obs, size_t len, size_t st, void *u) {
    (void)obs;
    (void)len;
    (void)st;
    (void)u;
    return ROVER_CHOICE_LEAVE;
}

typedef struct save_args {
    const rover_policy *p;
    const rover_learner *l;
    const rover_model *m;
    const char *path;
} save_args;

static int save_it(void *arg) {
    save_args *a = arg;
    return a->p ? rover_policy_save(a->p, a->m, a->path) : rover_learner_save(a->l, a->path);
}

static void save_errors(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
    rover_policy *cb = NULL, *th = NULL, *tab = NULL;
    int32_t table[60] = {0};
    CHECK_OK(rover_policy_create_tabular(&tab, a, table, 60));
    CHECK_OK(rover_policy_create_threshold(&th, 3));
    /* A callback policy is code, not data. */
    CHECK_OK(rover_policy_create_callback(&cb, a, dummy_callback, NULL));
    EXPECT_ERROR(rover_policy_save(cb, m, g_path), ROVER_E_INVALID_ARGUMENT, "callback");
    assert_int_equal(test_dir_entries(g_dir), 0);
    /* A tabular policy saved for a model its abstraction does not fit. */
    rover_model *other = TEST_MODEL({"day_length", 10.0});
    rover_clear_error();
    int rc = rover_policy_save(tab, other, g_path);
    assert_true(rc == ROVER_E_MISMATCH || rc == ROVER_E_INVALID_ARGUMENT);
    EXPECT_MESSAGE_HAS("rover_policy_save");
    assert_int_equal(test_dir_entries(g_dir), 0);
    /* Into a directory that does not exist. */
    const char *nowhere = file_in_dir("missing/policy.json");
    EXPECT_ERROR(rover_policy_save(th, m, nowhere), ROVER_E_IO, "missing");
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 1));
    EXPECT_ERROR(rover_learner_save(l, nowhere), ROVER_E_IO, "missing");
    assert_int_equal(test_dir_entries(g_dir), 0);
    /* Over an existing file: replaced whole, no temporary file left. */
    CHECK_OK(rover_policy_save(tab, m, g_path));
    CHECK_OK(rover_policy_save(th, m, g_path));
    assert_int_equal(test_dir_entries(g_dir), 1);
    rover_policy *back = NULL;
    CHECK_OK(rover_policy_load(&back, m, g_path, 0));
    int kind;
    CHECK_OK(rover_policy_kind_get(back, &kind));
    assert_int_equal(kind, ROVER_POLICY_THRESHOLD);
    rover_policy_destroy(back);
    CHECK_OK(rover_learner_save(l, g_path));
    assert_int_equal(test_dir_entries(g_dir), 1);
    /* A save that fails half-way leaves the good file as it was, and no temporary file. */
    size_t good_len;
    char *good = test_read_file(g_path, &good_len);
    save_args sa = {tab, NULL, m, g_path};
    EXPECT_STATUS(test_with_file_size_limit(100, save_it, &sa), ROVER_E_IO);
    save_args sl = {NULL, l, m, g_path};
    EXPECT_STATUS(test_with_file_size_limit(100, save_it, &sl), ROVER_E_IO);
    size_t now_len;
    char *now = test_read_file(g_path, &now_len);
    assert_int_equal(now_len, good_len);
    assert_memory_equal(now, good, good_len);
    assert_int_equal(test_dir_entries(g_dir), 1);
    free(good);
    free(now);
    /* NULL arguments. */
    EXPECT_ERROR(rover_policy_save(NULL, m, g_path), ROVER_E_INVALID_ARGUMENT, "policy");
    EXPECT_ERROR(rover_policy_save(th, NULL, g_path), ROVER_E_INVALID_ARGUMENT, "model");
    EXPECT_ERROR(rover_policy_save(th, m, NULL), ROVER_E_INVALID_ARGUMENT, "path");
    EXPECT_ERROR(rover_learner_save(NULL, g_path), ROVER_E_INVALID_ARGUMENT, "learner");
    EXPECT_ERROR(rover_learner_save(l, NULL), ROVER_E_INVALID_ARGUMENT, "path");
    unlink(g_path);
    rover_learner_destroy(l);
    rover_policy_destroy(cb);
    rover_policy_destroy(th);
    rover_policy_destroy(tab);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
    rover_model_destroy(other);
}

/* ------------------------------------------------------------------------ */
/* Corrupt files.                                                            */

static void templates_are_valid(void **state) {
    (void)state;
    rover_model *m = test_model();
    policy_doc pd;
    policy_doc_init(&pd, m);
    char *doc = build(&pd.f);
    test_write_text(g_path, doc);
    free(doc);
    rover_policy *p = NULL;
    CHECK_OK(rover_policy_load(&p, m, g_path, 0));
    int32_t t[60];
    CHECK_OK(rover_policy_table(p, t, 60));
    for (int i = 0; i < 60; ++i) assert_int_equal(t[i], 1);
    rover_policy_destroy(p);
    /* The threshold variant. */
    doc_fields f = pd.f;
    f.kind = "\"threshold\"";
    f.threshold = "4";
    f.abstraction = OMIT;
    f.choices = OMIT;
    doc = build(&f);
    test_write_text(g_path, doc);
    free(doc);
    CHECK_OK(rover_policy_load(&p, m, g_path, 0));
    int32_t th;
    CHECK_OK(rover_policy_thresholds(p, &th, 1, NULL));
    assert_int_equal(th, 4);
    rover_policy_destroy(p);
    policy_doc_free(&pd);

    learner_doc ld;
    learner_doc_init(&ld, m);
    doc = build(&ld.f);
    test_write_text(g_path, doc);
    free(doc);
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_load(&l, m, g_path, 0));
    double q[120], v;
    uint64_t vis[120], e;
    CHECK_OK(rover_learner_q(l, q, 120));
    CHECK_OK(rover_learner_visits(l, vis, 120));
    for (int i = 0; i < 120; ++i) {
        CHECK_DBL_EQ(q[i], i % 2 ? 1.5 : 0.5);
        assert_int_equal(vis[i], i % 2 ? 2 : 1);
    }
    CHECK_OK(rover_learner_episodes(l, &e));
    assert_int_equal(e, 10);
    CHECK_OK(rover_learner_get(l, "alpha", &v));
    CHECK_DBL_EQ(v, 0.25);
    CHECK_OK(rover_learner_get(l, "epsilon", &v));
    CHECK_DBL_EQ(v, 0.125);
    CHECK_OK(rover_learner_get(l, "initial_q", &v));
    CHECK_DBL_EQ(v, 0.5);
    rover_learner_destroy(l);
    CHECK_OK(rover_policy_load(&p, m, g_path, 0)); /* its greedy policy: all investigate */
    CHECK_OK(rover_policy_table(p, t, 60));
    for (int i = 0; i < 60; ++i) assert_int_equal(t[i], 1);
    rover_policy_destroy(p);
    learner_doc_free(&ld);
    rover_model_destroy(m);
}

static void not_json(void **state) {
    (void)state;
    rover_model *m = test_model();
    /* Empty. */
    test_write_file(g_path, "", 0);
    policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "file.json");
    learner_load_fails(m, g_path, 0, ROVER_E_PARSE, "file.json");
    /* Truncated: the first half of a good file. */
    rover_policy *p = NULL;
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
    int32_t table[60] = {0};
    CHECK_OK(rover_policy_create_tabular(&p, a, table, 60));
    CHECK_OK(rover_policy_save(p, m, g_path));
    size_t len;
    char *good = test_read_file(g_path, &len);
    for (size_t cut = 1; cut < len - 2; cut += len / 7) {
        test_write_file(g_path, good, cut);
        policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "invalid JSON");
    }
    free(good);
    /* Not JSON at all. */
    test_write_text(g_path, "hello, world\n");
    policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "invalid JSON");
    test_write_text(g_path, "{\"format\": \"rover-mdp/policy\", \"version\": 1,}");
    policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "invalid JSON");
    test_write_text(g_path, "{\"format\": \"rover-mdp/policy\"} extra");
    policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "invalid JSON");
    /* Binary garbage, NUL bytes included. */
    unsigned char junk[1024];
    uint64_t rng = 12;
    for (int round = 0; round < 8; ++round) {
        for (size_t i = 0; i < sizeof junk; ++i) junk[i] = (unsigned char)test_rand(&rng);
        junk[0] = round % 2 ? '{' : junk[0];
        test_write_file(g_path, junk, sizeof junk);
        policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "file.json");
        learner_load_fails(m, g_path, 0, ROVER_E_PARSE, "file.json");
    }
    /* JSON, but not an object. */
    test_write_text(g_path, "[1, 2, 3]");
    policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "object");
    learner_load_fails(m, g_path, 0, ROVER_E_PARSE, "object");
    test_write_text(g_path, "\"rover-mdp/policy\"");
    policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "object");
    rover_policy_destroy(p);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void write_nested(const char *path, size_t depth, const char *open, const char *close) {
    text t = {malloc(16), 0, 16};
    for (size_t i = 0; i < depth; ++i) put(&t, "%s", open);
    for (size_t i = 0; i < depth; ++i) put(&t, "%s", close);
    test_write_file(path, t.s, t.len);
    free(t.s);
}

static void deep_nesting(void **state) {
    (void)state;
    rover_model *m = test_model();
    /* 32 levels are parsed (then refused as not an object); 33 are refused as too deep. */
    write_nested(g_path, 32, "[", "]");
    policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "object");
    assert_null(strstr(rover_last_error(), "nesting"));
    write_nested(g_path, 33, "[", "]");
    policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "nesting");
    learner_load_fails(m, g_path, 0, ROVER_E_PARSE, "nesting");
    write_nested(g_path, 200000, "[", "]");
    policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "nesting");
    write_nested(g_path, 100000, "{\"a\":", "}");
    policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "nesting");
    /* Brackets inside strings do not count. */
    policy_doc pd;
    policy_doc_init(&pd, m);
    doc_fields f = pd.f;
    char kind[200];
    snprintf(kind, sizeof kind, "\"%s\"", "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[");
    f.kind = kind;
    policy_doc_fails(m, &f, ROVER_E_PARSE, "kind");
    assert_null(strstr(rover_last_error(), "nesting"));
    /* Deep nesting inside an otherwise valid document. */
    text t = {malloc(16), 0, 16};
    for (int i = 0; i < 40; ++i) put(&t, "[");
    put(&t, "0");
    for (int i = 0; i < 40; ++i) put(&t, "]");
    f = pd.f;
    f.choices = t.s;
    policy_doc_fails(m, &f, ROVER_E_PARSE, "nesting");
    free(t.s);
    policy_doc_free(&pd);
    rover_model_destroy(m);
}

static void format_and_version(void **state) {
    (void)state;
    rover_model *m = test_model();
    policy_doc pd;
    policy_doc_init(&pd, m);
    const char *bad_formats[] = {"\"rover-mdp/params\"", "\"rover-mdp/policy2\"", "\"\"", "5", "null", "[\"x\"]", OMIT};
    for (size_t i = 0; i < sizeof bad_formats / sizeof bad_formats[0]; ++i) {
        doc_fields f = pd.f;
        f.format = bad_formats[i];
        policy_doc_fails(m, &f, ROVER_E_PARSE, "format");
    }
    const char *bad_versions[] = {"2", "0", "-1", "1.5", "\"1\"", "null", OMIT};
    for (size_t i = 0; i < sizeof bad_versions / sizeof bad_versions[0]; ++i) {
        doc_fields f = pd.f;
        f.version = bad_versions[i];
        policy_doc_fails(m, &f, ROVER_E_PARSE, "version");
    }
    /* A number too large for a double is a JSON error (named by position, not field). */
    {
        doc_fields f = pd.f;
        f.version = "1e400";
        policy_doc_fails(m, &f, ROVER_E_PARSE, "file.json");
    }
    policy_doc_free(&pd);

    learner_doc ld;
    learner_doc_init(&ld, m);
    for (size_t i = 0; i < sizeof bad_formats / sizeof bad_formats[0]; ++i) {
        doc_fields f = ld.f;
        f.format = bad_formats[i];
        learner_doc_fails(m, &f, ROVER_E_PARSE, "format");
    }
    {
        doc_fields f = ld.f;
        f.format = "\"rover-mdp/policy\"";
        learner_doc_fails(m, &f, ROVER_E_PARSE, "format");
    }
    for (size_t i = 0; i < sizeof bad_versions / sizeof bad_versions[0]; ++i) {
        doc_fields f = ld.f;
        f.version = bad_versions[i];
        learner_doc_fails(m, &f, ROVER_E_PARSE, "version");
        /* The policy loader reads learner files with the same rules. */
        char *doc = build(&f);
        test_write_text(g_path, doc);
        free(doc);
        policy_load_fails(m, g_path, 0, ROVER_E_PARSE, "version");
    }
    learner_doc_free(&ld);
    rover_model_destroy(m);
}

static void policy_fields(void **state) {
    (void)state;
    rover_model *m = test_model();
    policy_doc pd;
    policy_doc_init(&pd, m);
    struct {
        const char *kind, *threshold, *choices, *abstraction, *fingerprint;
        int status;
        const char *what;
    } cases[] = {
        /* kind */
        {"5", NULL, NULL, NULL, NULL, ROVER_E_PARSE, "kind"},
        {"\"random\"", NULL, NULL, NULL, NULL, ROVER_E_PARSE, "kind"},
        {"null", NULL, NULL, NULL, NULL, ROVER_E_PARSE, "kind"},
        {OMIT, NULL, NULL, NULL, NULL, ROVER_E_PARSE, "kind"},
        /* threshold */
        {"\"threshold\"", "11", OMIT, OMIT, NULL, ROVER_E_PARSE, "threshold"},
        {"\"threshold\"", "-1", OMIT, OMIT, NULL, ROVER_E_PARSE, "threshold"},
        {"\"threshold\"", "4.5", OMIT, OMIT, NULL, ROVER_E_PARSE, "threshold"},
        {"\"threshold\"", "\"4\"", OMIT, OMIT, NULL, ROVER_E_PARSE, "threshold"},
        {"\"threshold\"", "1e300", OMIT, OMIT, NULL, ROVER_E_PARSE, "threshold"},
        {"\"threshold\"", "18446744073709551616", OMIT, OMIT, NULL, ROVER_E_PARSE, "threshold"},
        {"\"threshold\"", OMIT, OMIT, OMIT, NULL, ROVER_E_PARSE, "threshold"},
        /* choices */
        {NULL, NULL, "{}", NULL, NULL, ROVER_E_PARSE, "choices"},
        {NULL, NULL, "\"111\"", NULL, NULL, ROVER_E_PARSE, "choices"},
        {NULL, NULL, "[]", NULL, NULL, ROVER_E_PARSE, "choices"},
        {NULL, NULL, OMIT, NULL, NULL, ROVER_E_PARSE, "choices"},
        /* abstraction */
        {NULL, NULL, NULL, "[]", NULL, ROVER_E_PARSE, "abstraction"},
        {NULL, NULL, NULL, "6", NULL, ROVER_E_PARSE, "abstraction"},
        {NULL, NULL, NULL, OMIT, NULL, ROVER_E_PARSE, "abstraction"},
        /* fingerprint */
        {NULL, NULL, NULL, NULL, "123", ROVER_E_PARSE, "model_fingerprint"},
        {NULL, NULL, NULL, NULL, "null", ROVER_E_PARSE, "model_fingerprint"},
        {NULL, NULL, NULL, NULL, OMIT, ROVER_E_PARSE, "model_fingerprint"},
        {NULL, NULL, NULL, NULL, "\"0000000000000000\"", ROVER_E_MISMATCH, "fingerprint"},
        {NULL, NULL, NULL, NULL, "\"not-a-fingerprint\"", ROVER_E_MISMATCH, "fingerprint"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        doc_fields f = pd.f;
        if (cases[i].kind) f.kind = cases[i].kind;
        if (cases[i].threshold) f.threshold = cases[i].threshold;
        if (cases[i].choices) f.choices = cases[i].choices;
        if (cases[i].abstraction) f.abstraction = cases[i].abstraction;
        if (cases[i].fingerprint) f.fingerprint = cases[i].fingerprint;
        policy_doc_fails(m, &f, cases[i].status, cases[i].what);
    }
    /* choices: wrong length, and entries that are not 0 or 1. */
    const size_t lengths[] = {59, 61, 1, 600};
    for (size_t i = 0; i < sizeof lengths / sizeof lengths[0]; ++i) {
        char *c = array_json(lengths[i], "0", (size_t)-1, NULL);
        doc_fields f = pd.f;
        f.choices = c;
        policy_doc_fails(m, &f, ROVER_E_PARSE, "choices");
        free(c);
    }
    const char *bad_choices[] = {"2", "-1", "0.5", "true", "null", "\"1\"", "[1]", "1e300"};
    for (size_t i = 0; i < sizeof bad_choices / sizeof bad_choices[0]; ++i) {
        char *c = array_json(60, "1", 17, bad_choices[i]);
        doc_fields f = pd.f;
        f.choices = c;
        policy_doc_fails(m, &f, ROVER_E_PARSE, "choices[17]");
        free(c);
    }
    policy_doc_free(&pd);
    rover_model_destroy(m);
}

static void abstraction_fields(void **state) {
    (void)state;
    rover_model *m = test_model();
    policy_doc pd;
    policy_doc_init(&pd, m);
    learner_doc ld;
    learner_doc_init(&ld, m);
    struct {
        const char *tb, *bb, *sb, *db, *day, *cap, *sto;
        int status;
        const char *what;
    } cases[] = {
        {"0", "1", "1", "1", "12", "10", "4", ROVER_E_PARSE, "time_bins"},
        {"1025", "1", "1", "1", "12", "10", "4", ROVER_E_PARSE, "time_bins"},
        {"-6", "1", "1", "1", "12", "10", "4", ROVER_E_PARSE, "time_bins"},
        {"6.5", "1", "1", "1", "12", "10", "4", ROVER_E_PARSE, "time_bins"},
        {"\"6\"", "1", "1", "1", "12", "10", "4", ROVER_E_PARSE, "time_bins"},
        {"1e30", "1", "1", "1", "12", "10", "4", ROVER_E_PARSE, "time_bins"},
        {"6", "0", "1", "1", "12", "10", "4", ROVER_E_PARSE, "battery_bins"},
        {"6", "null", "1", "1", "12", "10", "4", ROVER_E_PARSE, "battery_bins"},
        {"6", "1", "6", "1", "12", "10", "4", ROVER_E_PARSE, "storage_bins"}, /* storage 4: at most 5 */
        {"6", "1", "0", "1", "12", "10", "4", ROVER_E_PARSE, "storage_bins"},
        {"6", "1", "1", "2", "12", "10", "4", ROVER_E_PARSE, "difficulty_bins"},
        {"6", "1", "1", "0", "12", "10", "4", ROVER_E_PARSE, "difficulty_bins"},
        {"6", "1", "1", "1", "\"12\"", "10", "4", ROVER_E_PARSE, "day_length"},
        {"6", "1", "1", "1", "12", "null", "4", ROVER_E_PARSE, "battery_capacity"},
        {"6", "1", "1", "1", "12", "10", "[4]", ROVER_E_PARSE, "storage_capacity"},
        /* Too many states. */
        {"1024", "1024", "1", "1", "12", "10", "4", ROVER_E_LIMIT, "states"},
        {"1000", "1001", "1", "1", "12", "10", "4", ROVER_E_LIMIT, "states"},
        /* Ranges of another model. */
        {"6", "1", "1", "1", "13", "10", "4", ROVER_E_MISMATCH, "day_length"},
        {"6", "1", "1", "1", "12", "9.5", "4", ROVER_E_MISMATCH, "battery_capacity"},
        {"6", "1", "1", "1", "12", "10", "3", ROVER_E_MISMATCH, "storage_capacity"},
        {"6", "1", "1", "1", "12.000000000000002", "10", "4", ROVER_E_MISMATCH, "day_length"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        char *abs = abstraction_json(cases[i].tb, cases[i].bb, cases[i].sb, cases[i].db, cases[i].day, cases[i].cap,
                                     cases[i].sto);
        doc_fields f = pd.f;
        f.abstraction = abs;
        policy_doc_fails(m, &f, cases[i].status, cases[i].what);
        f = ld.f;
        f.abstraction = abs;
        learner_doc_fails(m, &f, cases[i].status, cases[i].what);
        free(abs);
    }
    /* Missing abstraction fields. */
    const char *partial = "{\"time_bins\": 6, \"battery_bins\": 1, \"storage_bins\": 1, \"day_length\": 12,"
                          " \"battery_capacity\": 10, \"storage_capacity\": 4}";
    doc_fields f = pd.f;
    f.abstraction = partial;
    policy_doc_fails(m, &f, ROVER_E_PARSE, "difficulty_bins");
    /* A valid abstraction with another state count needs its own number of choices. */
    char *abs = abstraction_json("3", "1", "1", "3", "12", "10", "4");
    f = pd.f;
    f.abstraction = abs;
    policy_doc_fails(m, &f, ROVER_E_PARSE, "choices");
    char *c90 = array_json(90, "0", (size_t)-1, NULL);
    f.choices = c90;
    char *doc = build(&f);
    test_write_text(g_path, doc);
    free(doc);
    rover_policy *p = NULL;
    CHECK_OK(rover_policy_load(&p, m, g_path, 0));
    size_t n = 0;
    CHECK_OK(rover_policy_state_count(p, &n));
    assert_int_equal(n, 90);
    rover_policy_destroy(p);
    free(c90);
    free(abs);
    policy_doc_free(&pd);
    learner_doc_free(&ld);
    rover_model_destroy(m);
}

static void learner_fields(void **state) {
    (void)state;
    rover_model *m = test_model();
    learner_doc ld;
    learner_doc_init(&ld, m);
    /* q and visits: rows that are not pairs, and bad values. */
    struct {
        int which; /* 0: q, 1: visits */
        size_t rows;
        const char *elem, *special;
        const char *what;
    } rows[] = {
        {0, 60, "[0, 0]", "[1]", "q[17]"},
        {0, 60, "[0, 0]", "[1, 2, 3]", "q[17]"},
        {0, 60, "[0, 0]", "5", "q[17]"},
        {0, 60, "[0, 0]", "{\"leave\": 1, \"investigate\": 2}", "q[17]"},
        {0, 60, "[0, 0]", "[1, \"NaN\"]", "q[17][1]"},
        {0, 60, "[0, 0]", "[1, null]", "q[17][1]"},
        {0, 60, "[0, 0]", "[1e999, 0]", "file.json"}, /* overflow: a JSON error, or not finite */
        {0, 60, "[0, 0]", "[-1e999, 0]", "file.json"},
        {0, 60, "[0, 0]", "[true, 0]", "q[17][0]"},
        {0, 59, "[0, 0]", NULL, "\"q\""},
        {0, 61, "[0, 0]", NULL, "\"q\""},
        {1, 60, "[0, 0]", "[1]", "visits[17]"},
        {1, 60, "[0, 0]", "[-1, 0]", "visits[17][0]"},
        {1, 60, "[0, 0]", "[0, 1.5]", "visits[17][1]"},
        {1, 60, "[0, 0]", "[0, 1e300]", "visits[17][1]"},
        {1, 60, "[0, 0]", "[0, \"3\"]", "visits[17][1]"},
        {1, 60, "[0, 0]", "[0, 18446744073709551616]", "visits[17][1]"},
        {1, 0, "[0, 0]", NULL, "visits"},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; ++i) {
        char *arr = array_json(rows[i].rows, rows[i].elem, 17, rows[i].special);
        doc_fields f = ld.f;
        if (rows[i].which == 0) f.q = arr;
        else f.visits = arr;
        learner_doc_fails(m, &f, ROVER_E_PARSE, rows[i].what);
        /* The policy loader validates a learner file completely as well. */
        policy_load_fails(m, g_path, 0, ROVER_E_PARSE, rows[i].what);
        free(arr);
    }
    {
        doc_fields f = ld.f;
        f.q = "{}";
        learner_doc_fails(m, &f, ROVER_E_PARSE, "\"q\"");
        f = ld.f;
        f.q = OMIT;
        learner_doc_fails(m, &f, ROVER_E_PARSE, "\"q\"");
        f = ld.f;
        f.visits = OMIT;
        learner_doc_fails(m, &f, ROVER_E_PARSE, "visits");
    }
    /* Settings. */
    const struct {
        const char *settings, *what;
    } settings[] = {
        {"{\"alpha\": 0, \"epsilon\": 0.1, \"initial_q\": 0}", "alpha"},
        {"{\"alpha\": 1.5, \"epsilon\": 0.1, \"initial_q\": 0}", "alpha"},
        {"{\"alpha\": -0.1, \"epsilon\": 0.1, \"initial_q\": 0}", "alpha"},
        {"{\"alpha\": \"0.1\", \"epsilon\": 0.1, \"initial_q\": 0}", "alpha"},
        {"{\"epsilon\": 0.1, \"initial_q\": 0}", "alpha"},
        {"{\"alpha\": 0.1, \"epsilon\": -0.5, \"initial_q\": 0}", "epsilon"},
        {"{\"alpha\": 0.1, \"epsilon\": 1.01, \"initial_q\": 0}", "epsilon"},
        {"{\"alpha\": 0.1, \"epsilon\": null, \"initial_q\": 0}", "epsilon"},
        {"{\"alpha\": 0.1, \"epsilon\": 0.1, \"initial_q\": 1e999}", "file.json"},
        {"{\"alpha\": 0.1, \"epsilon\": 0.1, \"initial_q\": [0]}", "initial_q"},
        {"{\"alpha\": 0.1, \"epsilon\": 0.1}", "initial_q"},
        {"[0.1, 0.1, 0]", "settings"},
        {OMIT, "settings"},
    };
    for (size_t i = 0; i < sizeof settings / sizeof settings[0]; ++i) {
        doc_fields f = ld.f;
        f.settings = settings[i].settings;
        learner_doc_fails(m, &f, ROVER_E_PARSE, settings[i].what);
    }
    /* Seed and episode count. */
    const struct {
        const char *seed, *episodes, *what;
    } counts[] = {
        {"-1", NULL, "seed"},      {"1.5", NULL, "seed"},      {"\"7\"", NULL, "seed"},
        {OMIT, NULL, "seed"},      {NULL, "-5", "episodes"},   {NULL, "2.5", "episodes"},
        {NULL, "null", "episodes"}, {NULL, OMIT, "episodes"}, {NULL, "1e30", "episodes"},
    };
    for (size_t i = 0; i < sizeof counts / sizeof counts[0]; ++i) {
        doc_fields f = ld.f;
        if (counts[i].seed) f.seed = counts[i].seed;
        if (counts[i].episodes) f.episodes = counts[i].episodes;
        learner_doc_fails(m, &f, ROVER_E_PARSE, counts[i].what);
    }
    /* The largest seed is a valid seed. */
    {
        doc_fields f = ld.f;
        f.seed = "18446744073709551615";
        char *doc = build(&f);
        test_write_text(g_path, doc);
        free(doc);
        rover_learner *l = NULL;
        CHECK_OK(rover_learner_load(&l, m, g_path, 0));
        rover_learner_destroy(l);
    }
    learner_doc_free(&ld);
    rover_model_destroy(m);
}

/* A file made for another model: refused, or loaded with a warning when allowed. */
static void model_fingerprint(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_model *other = TEST_MODEL({"picture_energy", 0.5}); /* same ranges, other parameters */
    char fp[17];
    fingerprint_hex(m, fp);
    assert_true(test_fingerprint(m) != test_fingerprint(other));
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 6, 1, 1, 1));
    int32_t table[60];
    for (int i = 0; i < 60; ++i) table[i] = i % 10 >= 3;
    rover_policy *tab = NULL, *th = NULL;
    CHECK_OK(rover_policy_create_tabular(&tab, a, table, 60));
    CHECK_OK(rover_policy_create_threshold(&th, 6));
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 3));
    CHECK_OK(rover_learner_run(l, 50));

    char p_tab[4400], p_th[4400], p_l[4400];
    snprintf(p_tab, sizeof p_tab, "%s", file_in_dir("tab.json"));
    snprintf(p_th, sizeof p_th, "%s", file_in_dir("th.json"));
    snprintf(p_l, sizeof p_l, "%s", file_in_dir("learner.json"));
    CHECK_OK(rover_policy_save(tab, m, p_tab));
    CHECK_OK(rover_policy_save(th, m, p_th));
    CHECK_OK(rover_learner_save(l, p_l));
    const char *files[3] = {p_tab, p_th, p_l};
    for (int i = 0; i < 3; ++i) {
        policy_load_fails(other, files[i], 0, ROVER_E_MISMATCH, fp);
        /* Allowed: loaded, with a warning naming both fingerprints. */
        rover_policy *p = (rover_policy *)&p;
        rover_clear_error();
        CHECK_OK(rover_policy_load(&p, other, files[i], ROVER_LOAD_ALLOW_MODEL_MISMATCH));
        assert_true(p != (rover_policy *)&p);
        EXPECT_MESSAGE_HAS("warning");
        EXPECT_MESSAGE_HAS(fp);
        rover_policy_destroy(p);
        /* Unknown flag bits are refused. */
        policy_load_fails(m, files[i], 2u, ROVER_E_INVALID_ARGUMENT, "flags");
        policy_load_fails(m, files[i], 0x80000000u, ROVER_E_INVALID_ARGUMENT, "flags");
    }
    learner_load_fails(other, p_l, 0, ROVER_E_MISMATCH, fp);
    rover_learner *back = (rover_learner *)&back;
    rover_clear_error();
    CHECK_OK(rover_learner_load(&back, other, p_l, ROVER_LOAD_ALLOW_MODEL_MISMATCH));
    EXPECT_MESSAGE_HAS("warning");
    uint64_t e;
    CHECK_OK(rover_learner_episodes(back, &e));
    assert_int_equal(e, 50);
    rover_learner_destroy(back);
    learner_load_fails(m, p_l, 4u, ROVER_E_INVALID_ARGUMENT, "flags");
    /* The flag does not excuse other ranges: the abstraction cannot fit. */
    rover_model *ranges = TEST_MODEL({"day_length", 10.0});
    policy_load_fails(ranges, p_tab, ROVER_LOAD_ALLOW_MODEL_MISMATCH, ROVER_E_MISMATCH, "day_length");
    learner_load_fails(ranges, p_l, ROVER_LOAD_ALLOW_MODEL_MISMATCH, ROVER_E_MISMATCH, "day_length");
    rover_model_destroy(ranges);
    unlink(p_tab);
    unlink(p_th);
    unlink(p_l);
    rover_learner_destroy(l);
    rover_policy_destroy(tab);
    rover_policy_destroy(th);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
    rover_model_destroy(other);
}

static void file_errors(void **state) {
    (void)state;
    rover_model *m = test_model();
    const char *missing = file_in_dir("no-such-file.json");
    char missing_copy[4400];
    snprintf(missing_copy, sizeof missing_copy, "%s", missing);
    policy_load_fails(m, missing_copy, 0, ROVER_E_IO, "no-such-file.json");
    learner_load_fails(m, missing_copy, 0, ROVER_E_IO, "no-such-file.json");
    policy_load_fails(m, g_dir, 0, ROVER_E_IO, g_dir);
    learner_load_fails(m, g_dir, 0, ROVER_E_IO, g_dir);
    /* Over the size limit (16 MiB): refused before parsing. */
    size_t len = 16u * 1024u * 1024u + 16u;
    char *big = malloc(len);
    memset(big, ' ', len);
    big[0] = '{';
    big[len - 1] = '}';
    test_write_file(g_path, big, len);
    free(big);
    policy_load_fails(m, g_path, 0, ROVER_E_LIMIT, "limit");
    learner_load_fails(m, g_path, 0, ROVER_E_LIMIT, "limit");
    unlink(g_path);
    /* NULL arguments. */
    rover_policy *p = (rover_policy *)&p;
    EXPECT_ERROR(rover_policy_load(&p, m, NULL, 0), ROVER_E_INVALID_ARGUMENT, "path");
    EXPECT_ERROR(rover_policy_load(NULL, m, g_path, 0), ROVER_E_INVALID_ARGUMENT, "out");
    CHECK_OK(rover_policy_create_threshold(&p, 2));
    CHECK_OK(rover_policy_save(p, m, g_path));
    rover_policy_destroy(p);
    p = (rover_policy *)&p;
    EXPECT_ERROR(rover_policy_load(&p, NULL, g_path, 0), ROVER_E_INVALID_ARGUMENT, "model");
    assert_true(p == (rover_policy *)&p);
    rover_learner *l = (rover_learner *)&l;
    EXPECT_ERROR(rover_learner_load(&l, NULL, g_path, 0), ROVER_E_INVALID_ARGUMENT, "model");
    EXPECT_ERROR(rover_learner_load(&l, m, NULL, 0), ROVER_E_INVALID_ARGUMENT, "path");
    EXPECT_ERROR(rover_learner_load(NULL, m, g_path, 0), ROVER_E_INVALID_ARGUMENT, "out");
    assert_true(l == (rover_learner *)&l);
    unlink(g_path);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(threshold_round_trip, setup, teardown),
        cmocka_unit_test_setup_teardown(tabular_round_trip, setup, teardown),
        cmocka_unit_test_setup_teardown(learner_round_trip, setup, teardown),
        cmocka_unit_test_setup_teardown(save_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(templates_are_valid, setup, teardown),
        cmocka_unit_test_setup_teardown(not_json, setup, teardown),
        cmocka_unit_test_setup_teardown(deep_nesting, setup, teardown),
        cmocka_unit_test_setup_teardown(format_and_version, setup, teardown),
        cmocka_unit_test_setup_teardown(policy_fields, setup, teardown),
        cmocka_unit_test_setup_teardown(abstraction_fields, setup, teardown),
        cmocka_unit_test_setup_teardown(learner_fields, setup, teardown),
        cmocka_unit_test_setup_teardown(model_fingerprint, setup, teardown),
        cmocka_unit_test_setup_teardown(file_errors, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
