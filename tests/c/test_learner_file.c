/*
 * Learner files of version 2 (the binary payload, docs/formats.md): exact
 * round trips of learners too large for the JSON format, a file written here
 * from the specification alone that the library loads, and refusal of
 * hostile or damaged files (header length, declared sizes, checksum, values)
 * with ROVER_E_PARSE or ROVER_E_LIMIT and the output pointer untouched.
 */
#include "test_common.h"

#include <float.h>

static char g_dir[4096];
static char g_path[4300];

static int setup(void **state) {
    (void)state;
    test_mkdtemp(g_dir, sizeof g_dir);
    snprintf(g_path, sizeof g_path, "%s/learner.rml", g_dir);
    return 0;
}

static int teardown(void **state) {
    (void)state;
    test_rmdir(g_dir);
    return 0;
}

static const unsigned char MAGIC[8] = {0x89, 'R', 'M', 'L', '\r', '\n', 0x1A, '\n'};

/* The checksum of the specification: FNV-1a over the payload's 64-bit
 * little-endian words. */
static uint64_t word_hash(const unsigned char *p, size_t words) {
    uint64_t h = 14695981039346656037ULL;
    for (size_t i = 0; i < words; ++i) {
        uint64_t w = 0;
        for (int b = 0; b < 8; ++b) w |= (uint64_t)p[8 * i + b] << (8 * b);
        h ^= w;
        h *= 1099511628211ULL;
    }
    return h;
}

static void put_le64(unsigned char *p, uint64_t v) {
    for (int b = 0; b < 8; ++b) p[b] = (unsigned char)(v >> (8 * b));
}

static void learner_load_fails(const rover_model *m, const char *path, int status, const char *what) {
    rover_learner *out = (rover_learner *)&out;
    EXPECT_ERROR(rover_learner_load(&out, m, path, 0), status, what);
    assert_true(out == (rover_learner *)&out);
    rover_policy *p = (rover_policy *)&p;
    EXPECT_ERROR(rover_policy_load(&p, m, path, 0), status, what);
    assert_true(p == (rover_policy *)&p);
}

/* A version-2 file built from the specification: `tb` time bins (no other
 * bins), Q(s, a) = s + a / 4, visits(s, a) = 2 s + a. `header_extra` is
 * inserted in the header object; `hlen_override` (if non-zero) replaces the
 * header length field; `bytes_override` replaces payload.bytes. */
typedef struct spec_file {
    unsigned char *data;
    size_t len, payload_at;
} spec_file;

static spec_file spec_build(const rover_model *m, uint32_t tb, uint32_t version, uint64_t bytes_override,
                            uint32_t hlen_override, double q0) {
    const size_t states = (size_t)tb * 10, words = 4 * states;
    unsigned char *payload = malloc(8 * words);
    assert_non_null(payload);
    for (size_t s = 0; s < states; ++s) {
        for (int a = 0; a < 2; ++a) {
            double q = (double)s + a / 4.0;
            if (s == 0 && a == 0) q = q0;
            uint64_t w;
            memcpy(&w, &q, 8);
            put_le64(payload + 8 * (2 * s + a), w);
            put_le64(payload + 8 * (2 * states + 2 * s + a), 2 * s + (uint64_t)a);
        }
    }
    char fp[17];
    snprintf(fp, sizeof fp, "%016llx", (unsigned long long)test_fingerprint(m));
    char header[2048];
    int hl = snprintf(header, sizeof header,
                      "{\"format\": \"rover-mdp/learner\", \"version\": %u, \"model_fingerprint\": \"%s\", "
                      "\"abstraction\": {\"time_bins\": %u, \"battery_bins\": 1, \"storage_bins\": 1, "
                      "\"difficulty_bins\": 1, \"day_length\": 12, \"battery_capacity\": 10, \"storage_capacity\": 4}, "
                      "\"settings\": {\"alpha\": 0.5, \"epsilon\": 0.25, \"initial_q\": 0}, \"seed\": 42, "
                      "\"episodes\": 7, \"payload\": {\"bytes\": %llu, \"checksum\": \"fnv1a64-words\", "
                      "\"checksum_value\": \"%016llx\"}}",
                      version, fp, tb, (unsigned long long)(bytes_override ? bytes_override : 8 * words),
                      (unsigned long long)word_hash(payload, words));
    assert_true(hl > 0 && (size_t)hl < sizeof header);
    spec_file f;
    f.payload_at = 12 + (size_t)hl;
    f.len = f.payload_at + 8 * words;
    f.data = malloc(f.len);
    assert_non_null(f.data);
    memcpy(f.data, MAGIC, 8);
    uint32_t hlen = hlen_override ? hlen_override : (uint32_t)hl;
    for (int b = 0; b < 4; ++b) f.data[8 + b] = (unsigned char)(hlen >> (8 * b));
    memcpy(f.data + 12, header, (size_t)hl);
    memcpy(f.data + f.payload_at, payload, 8 * words);
    free(payload);
    return f;
}

/* Writes to g_path a header for tb x bb bins whose payload.bytes is right,
 * followed by 64 bytes instead of the payload. */
static void header_only(const rover_model *m, uint32_t tb, uint32_t bb) {
    char fp[17];
    snprintf(fp, sizeof fp, "%016llx", (unsigned long long)test_fingerprint(m));
    char header[2048];
    int hl = snprintf(header, sizeof header,
                      "{\"format\": \"rover-mdp/learner\", \"version\": 2, \"model_fingerprint\": \"%s\", "
                      "\"abstraction\": {\"time_bins\": %u, \"battery_bins\": %u, \"storage_bins\": 1, "
                      "\"difficulty_bins\": 1, \"day_length\": 12, \"battery_capacity\": 10, \"storage_capacity\": 4}, "
                      "\"settings\": {\"alpha\": 0.5, \"epsilon\": 0.25, \"initial_q\": 0}, \"seed\": 42, "
                      "\"episodes\": 7, \"payload\": {\"bytes\": %llu, \"checksum\": \"fnv1a64-words\", "
                      "\"checksum_value\": \"0000000000000000\"}}",
                      fp, tb, bb, 320ULL * tb * bb);
    assert_true(hl > 0 && (size_t)hl < sizeof header);
    unsigned char buf[4096];
    memcpy(buf, MAGIC, 8);
    for (int b = 0; b < 4; ++b) buf[8 + b] = (unsigned char)((uint32_t)hl >> (8 * b));
    memcpy(buf + 12, header, (size_t)hl);
    memset(buf + 12 + hl, 0, 64);
    test_write_file(g_path, buf, 12 + (size_t)hl + 64);
}

static void big_round_trip(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_abstraction *a = NULL;
    /* 1024 x 7 x 10 = 71680 states: over the JSON format's 65536. */
    CHECK_OK(rover_abstraction_create(&a, m, 1024, 7, 1, 1));
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 99));
    CHECK_OK(rover_learner_set(l, "alpha", 0.3));
    CHECK_OK(rover_learner_run(l, 200));
    size_t n = 0;
    CHECK_OK(rover_learner_state_count(l, &n));
    assert_int_equal(n, 71680);
    double *q = malloc(2 * n * sizeof *q), *qb = malloc(2 * n * sizeof *qb);
    uint64_t *v = malloc(2 * n * sizeof *v), *vb = malloc(2 * n * sizeof *vb);
    assert_true(q && qb && v && vb);
    CHECK_OK(rover_learner_q(l, q, 2 * n));
    q[1] = 5e-324;
    q[2] = -0.0;
    q[3] = DBL_MAX;
    q[4] = -DBL_MAX;
    CHECK_OK(rover_learner_set_q(l, q, 2 * n));
    CHECK_OK(rover_learner_save(l, g_path));

    size_t len = 0;
    char *bytes = test_read_file(g_path, &len);
    assert_memory_equal(bytes, MAGIC, 8);
    assert_true(len > 32 * n && len < 32 * n + 65536 + 12);

    rover_learner *back = (rover_learner *)&back;
    CHECK_OK(rover_learner_load(&back, m, g_path, 0));
    CHECK_OK(rover_learner_q(back, qb, 2 * n));
    assert_memory_equal(q, qb, 2 * n * sizeof *q);
    CHECK_OK(rover_learner_visits(l, v, 2 * n));
    CHECK_OK(rover_learner_visits(back, vb, 2 * n));
    assert_memory_equal(v, vb, 2 * n * sizeof *v);
    uint64_t e = 0, seed = 0;
    CHECK_OK(rover_learner_episodes(back, &e));
    CHECK_OK(rover_learner_seed(back, &seed));
    assert_int_equal(e, 200);
    assert_int_equal(seed, 99);
    double alpha = 0;
    CHECK_OK(rover_learner_get(back, "alpha", &alpha));
    CHECK_DBL_EQ(alpha, 0.3);

    /* Saved again: byte for byte the same file. */
    const char *again = "again.rml";
    char path2[4400];
    snprintf(path2, sizeof path2, "%s/%s", g_dir, again);
    CHECK_OK(rover_learner_save(back, path2));
    size_t len2 = 0;
    char *bytes2 = test_read_file(path2, &len2);
    assert_int_equal(len, len2);
    assert_memory_equal(bytes, bytes2, len);

    /* It loads as its greedy policy too. */
    rover_policy *greedy = NULL, *loaded = NULL;
    CHECK_OK(rover_learner_policy(l, &greedy));
    CHECK_OK(rover_policy_load(&loaded, m, g_path, 0));
    int32_t *t1 = malloc(n * sizeof *t1), *t2 = malloc(n * sizeof *t2);
    CHECK_OK(rover_policy_table(greedy, t1, n));
    CHECK_OK(rover_policy_table(loaded, t2, n));
    assert_memory_equal(t1, t2, n * sizeof *t1);

    /* Damage: one payload bit, a missing last byte, an extra byte. */
    bytes[len - 3] ^= 0x10;
    test_write_file(g_path, bytes, len);
    learner_load_fails(m, g_path, ROVER_E_PARSE, "checksum");
    bytes[len - 3] ^= 0x10;
    test_write_file(g_path, bytes, len - 1);
    learner_load_fails(m, g_path, ROVER_E_PARSE, "bytes");
    bytes = realloc(bytes, len + 1);
    bytes[len] = 0;
    test_write_file(g_path, bytes, len + 1);
    learner_load_fails(m, g_path, ROVER_E_PARSE, "bytes");

    /* Another model: refused unless allowed, as for JSON files. */
    rover_model *other = test_model();
    CHECK_OK(rover_model_set(other, "wait_time", 0.3));
    test_write_file(g_path, bytes, len);
    rover_learner *out = (rover_learner *)&out;
    EXPECT_ERROR(rover_learner_load(&out, other, g_path, 0), ROVER_E_MISMATCH, "fingerprint");
    CHECK_OK(rover_learner_load(&out, other, g_path, ROVER_LOAD_ALLOW_MODEL_MISMATCH));
    rover_learner_destroy(out);
    rover_model_destroy(other);

    free(t1);
    free(t2);
    free(bytes);
    free(bytes2);
    free(q);
    free(qb);
    free(v);
    free(vb);
    rover_policy_destroy(greedy);
    rover_policy_destroy(loaded);
    rover_learner_destroy(l);
    rover_learner_destroy(back);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void small_learners_stay_json(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_abstraction *a = NULL;
    CHECK_OK(rover_abstraction_create(&a, m, 1024, 6, 1, 1)); /* 61440 states */
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_create(&l, m, a, 1));
    CHECK_OK(rover_learner_save(l, g_path));
    char *text = test_read_file(g_path, NULL);
    assert_true(text[0] == '{');
    assert_non_null(strstr(text, "\"version\": 1"));
    free(text);
    rover_learner_destroy(l);
    rover_abstraction_destroy(a);
    rover_model_destroy(m);
}

static void written_from_the_spec(void **state) {
    (void)state;
    rover_model *m = test_model();
    spec_file f = spec_build(m, 3, 2, 0, 0, 0.0);
    test_write_file(g_path, f.data, f.len);
    rover_learner *l = NULL;
    CHECK_OK(rover_learner_load(&l, m, g_path, 0));
    double q[60];
    uint64_t v[60];
    CHECK_OK(rover_learner_q(l, q, 60));
    CHECK_OK(rover_learner_visits(l, v, 60));
    for (int s = 0; s < 30; ++s) {
        CHECK_DBL_EQ(q[2 * s], (double)s);
        CHECK_DBL_EQ(q[2 * s + 1], s + 0.25);
        assert_int_equal(v[2 * s], 2 * s);
        assert_int_equal(v[2 * s + 1], 2 * s + 1);
    }
    uint64_t e = 0;
    CHECK_OK(rover_learner_episodes(l, &e));
    assert_int_equal(e, 7);
    rover_learner_destroy(l);
    free(f.data);
    rover_model_destroy(m);
}

static void hostile_headers(void **state) {
    (void)state;
    rover_model *m = test_model();
    spec_file f;
    /* Header lengths out of range or past the end of the file. */
    const uint32_t bad_lengths[] = {1, 65537, 0xFFFFFFFFu};
    for (size_t i = 0; i < sizeof bad_lengths / sizeof bad_lengths[0]; ++i) {
        f = spec_build(m, 3, 2, 0, bad_lengths[i], 0.0);
        test_write_file(g_path, f.data, f.len);
        learner_load_fails(m, g_path, ROVER_E_PARSE, "header length");
        free(f.data);
    }
    f = spec_build(m, 3, 2, 0, 0, 0.0);
    test_write_file(g_path, f.data, 20); /* the header cut short */
    learner_load_fails(m, g_path, ROVER_E_PARSE, "ends early");
    free(f.data);
    /* An unknown version. */
    f = spec_build(m, 3, 3, 0, 0, 0.0);
    test_write_file(g_path, f.data, f.len);
    learner_load_fails(m, g_path, ROVER_E_PARSE, "version");
    free(f.data);
    /* payload.bytes that does not match the abstraction. */
    f = spec_build(m, 3, 2, 8, 0, 0.0);
    test_write_file(g_path, f.data, f.len);
    learner_load_fails(m, g_path, ROVER_E_PARSE, "payload.bytes");
    free(f.data);
    /* A value that is not finite, under a valid checksum. */
    f = spec_build(m, 3, 2, 0, 0, NAN);
    test_write_file(g_path, f.data, f.len);
    learner_load_fails(m, g_path, ROVER_E_PARSE, "finite");
    free(f.data);
    /* A header that declares 10,000,000 states (the most allowed) on a small
     * file is refused on the file's size, before the tables are allocated;
     * one bin more is refused as over the limit. */
    header_only(m, 1000, 1000);
    learner_load_fails(m, g_path, ROVER_E_PARSE, "bytes");
    header_only(m, 1000, 1001);
    learner_load_fails(m, g_path, ROVER_E_LIMIT, "states");
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(big_round_trip, setup, teardown),
        cmocka_unit_test_setup_teardown(small_learners_stay_json, setup, teardown),
        cmocka_unit_test_setup_teardown(written_from_the_spec, setup, teardown),
        cmocka_unit_test_setup_teardown(hostile_headers, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
