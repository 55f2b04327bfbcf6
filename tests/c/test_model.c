/* The model: parameters, validation, JSON round trips, files. */
#include "test_common.h"

/* The dump and the fingerprint do not change: the model is untouched. */
#define CHECK_MODEL_UNCHANGED(m, before_json, before_fp)    \
    do {                                                    \
        char *after_ = test_model_json(m);                  \
        assert_string_equal(after_, (before_json));         \
        free(after_);                                       \
        assert_true(test_fingerprint(m) == (before_fp));    \
    } while (0)

static void defaults_create(void **state) {
    (void)state;
    rover_model *m = (rover_model *)&m; /* sentinel, must be replaced */
    CHECK_OK(rover_model_create(&m));
    assert_non_null(m);
    assert_true(m != (rover_model *)&m);
    /* Every default is a valid value of its parameter. */
    size_t n = rover_model_param_count();
    for (size_t i = 0; i < n; ++i) {
        const char *name;
        double lo, hi, v;
        int is_int;
        CHECK_OK(rover_model_param_info(i, &name, NULL, &lo, &hi, &is_int));
        CHECK_OK(rover_model_get(m, name, &v));
        assert_true(isfinite(v));
        assert_true(v >= lo && v <= hi);
        if (is_int) assert_true(v == floor(v));
    }
    rover_model_destroy(m);
}

static void param_info_table(void **state) {
    (void)state;
    size_t n = rover_model_param_count();
    assert_true(n > 0);
    assert_int_equal(rover_model_param_count(), n); /* stable */
    for (size_t i = 0; i < n; ++i) {
        const char *name = NULL, *unit = NULL;
        double lo = NAN, hi = NAN;
        int is_int = -1;
        CHECK_OK(rover_model_param_info(i, &name, &unit, &lo, &hi, &is_int));
        assert_non_null(name);
        assert_non_null(unit);
        assert_true(strlen(name) > 0);
        assert_true(isfinite(lo) && isfinite(hi) && lo <= hi);
        assert_true(is_int == 0 || is_int == 1);
        for (size_t j = 0; j < i; ++j) {
            const char *other;
            CHECK_OK(rover_model_param_info(j, &other, NULL, NULL, NULL, NULL));
            assert_string_not_equal(name, other);
        }
        /* Every output may be NULL. */
        CHECK_OK(rover_model_param_info(i, NULL, NULL, NULL, NULL, NULL));
    }
    const char *name = "untouched";
    EXPECT_ERROR(rover_model_param_info(n, &name, NULL, NULL, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "index");
    assert_string_equal(name, "untouched");
    EXPECT_STATUS(rover_model_param_info((size_t)-1, &name, NULL, NULL, NULL, NULL), ROVER_E_INVALID_ARGUMENT);
}

/* The explicit test model names every parameter of the library. */
static void explicit_test_model_is_complete(void **state) {
    (void)state;
    assert_int_equal(rover_model_param_count(), TEST_BASE_COUNT);
    for (size_t i = 0; i < rover_model_param_count(); ++i) {
        const char *name;
        CHECK_OK(rover_model_param_info(i, &name, NULL, NULL, NULL, NULL));
        int found = 0;
        for (size_t j = 0; j < TEST_BASE_COUNT; ++j) found |= strcmp(TEST_BASE[j].name, name) == 0;
        if (!found) {
            print_error("parameter %s is missing from TEST_BASE in test_common.h\n", name);
            fail();
        }
    }
    rover_model *m = test_model();
    for (size_t j = 0; j < TEST_BASE_COUNT; ++j) {
        double v;
        CHECK_OK(rover_model_get(m, TEST_BASE[j].name, &v));
        CHECK_DBL_EQ(v, TEST_BASE[j].value);
    }
    rover_model_destroy(m);
}

static double round_if(double v, int is_int, int up) { return is_int ? (up ? ceil(v) : floor(v)) : v; }

/* Every parameter can be read and set by name; a refused value changes nothing. */
static void get_set_each_parameter(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    size_t n = rover_model_param_count();
    for (size_t i = 0; i < n; ++i) {
        const char *name;
        double lo, hi, cur;
        int is_int;
        CHECK_OK(rover_model_param_info(i, &name, NULL, &lo, &hi, &is_int));
        CHECK_OK(rover_model_get(m, name, &cur));
        CHECK_OK(rover_model_set(m, name, cur)); /* its own value is always valid */

        double cand[] = {round_if((cur + hi) / 2, is_int, 1), round_if((cur + lo) / 2, is_int, 0), hi, lo,
                         round_if(cur + (hi - cur) / 16, is_int, 1), round_if(cur - (cur - lo) / 16, is_int, 0)};
        int accepted = 0;
        for (size_t c = 0; c < sizeof cand / sizeof cand[0]; ++c) {
            if (cand[c] == cur) continue;
            char *before = test_model_json(m);
            uint64_t fp = test_fingerprint(m);
            rover_clear_error();
            int rc = rover_model_set(m, name, cand[c]);
            if (rc == ROVER_OK) {
                ++accepted;
                double got;
                CHECK_OK(rover_model_get(m, name, &got));
                CHECK_DBL_EQ(got, cand[c]);
                assert_true(test_fingerprint(m) != fp);
                /* Only this parameter changed. */
                for (size_t j = 0; j < n; ++j) {
                    if (j == i) continue;
                    const char *other;
                    double a, b;
                    CHECK_OK(rover_model_param_info(j, &other, NULL, NULL, NULL, NULL));
                    CHECK_OK(rover_model_get(m, other, &a));
                    rover_model *ref = NULL;
                    CHECK_OK(rover_model_create_from_json(&ref, before, strlen(before)));
                    CHECK_OK(rover_model_get(ref, other, &b));
                    rover_model_destroy(ref);
                    CHECK_DBL_EQ(a, b);
                }
                CHECK_OK(rover_model_set(m, name, cur));
                CHECK_MODEL_UNCHANGED(m, before, fp);
            } else {
                /* In range but inconsistent with another parameter. */
                EXPECT_STATUS(rc, ROVER_E_INVALID_ARGUMENT);
                EXPECT_MESSAGE_HAS("rover_model_set");
                CHECK_MODEL_UNCHANGED(m, before, fp);
            }
            free(before);
        }
        if (accepted == 0) {
            print_error("no new value of %s was accepted\n", name);
            fail();
        }
    }
    rover_model_destroy(m);
}

/* Non-finite, out-of-range and non-integer values are refused, naming the parameter. */
static void invalid_values_refused(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    char *before = test_model_json(m);
    uint64_t fp = test_fingerprint(m);
    size_t n = rover_model_param_count();
    for (size_t i = 0; i < n; ++i) {
        const char *name;
        double lo, hi;
        int is_int;
        CHECK_OK(rover_model_param_info(i, &name, NULL, &lo, &hi, &is_int));
        double bad[] = {NAN, INFINITY, -INFINITY, nextafter(lo, -INFINITY), lo - 1.0, -1e308,
                        nextafter(hi, INFINITY), hi + 1.0, 1e308};
        for (size_t b = 0; b < sizeof bad / sizeof bad[0]; ++b) {
            EXPECT_ERROR(rover_model_set(m, name, bad[b]), ROVER_E_INVALID_ARGUMENT, name);
            EXPECT_MESSAGE_HAS("rover_model_set");
            CHECK_MODEL_UNCHANGED(m, before, fp);
        }
        if (is_int) {
            double frac[] = {lo + 0.5, hi - 0.5, lo + 1e-9, nextafter(hi, -INFINITY)};
            for (size_t b = 0; b < sizeof frac / sizeof frac[0]; ++b) {
                if (!(frac[b] > lo && frac[b] < hi)) continue;
                EXPECT_ERROR(rover_model_set(m, name, frac[b]), ROVER_E_INVALID_ARGUMENT, name);
                EXPECT_MESSAGE_HAS("integer");
                CHECK_MODEL_UNCHANGED(m, before, fp);
            }
        }
    }
    /* Unknown names. */
    EXPECT_ERROR(rover_model_set(m, "day_length ", 12.0), ROVER_E_INVALID_ARGUMENT, "day_length ");
    EXPECT_ERROR(rover_model_set(m, "", 12.0), ROVER_E_INVALID_ARGUMENT, "unknown");
    EXPECT_ERROR(rover_model_set(m, "DAY_LENGTH", 12.0), ROVER_E_INVALID_ARGUMENT, "DAY_LENGTH");
    double v = 42.0;
    EXPECT_ERROR(rover_model_get(m, "nope", &v), ROVER_E_INVALID_ARGUMENT, "nope");
    CHECK_DBL_EQ(v, 42.0);
    CHECK_MODEL_UNCHANGED(m, before, fp);
    free(before);
    rover_model_destroy(m);
}

/* Set on the explicit model, expect refusal naming `who`, and no change. */
static void refuse(rover_model *m, const char *name, double value, const char *who) {
    char *before = test_model_json(m);
    uint64_t fp = test_fingerprint(m);
    EXPECT_ERROR(rover_model_set(m, name, value), ROVER_E_INVALID_ARGUMENT, who);
    CHECK_MODEL_UNCHANGED(m, before, fp);
    free(before);
}

static void consistency_rules(void **state) {
    (void)state;
    rover_model *m = test_model();
    /* min > max pairs (the explicit model has min == max for each). */
    refuse(m, "picture_time_min", 0.75, "picture_time_min");
    refuse(m, "picture_time_max", 0.25, "picture_time_max");
    refuse(m, "spectrometer_time_min", 1.5, "spectrometer_time_min");
    refuse(m, "spectrometer_time_max", 0.5, "spectrometer_time_max");
    refuse(m, "traverse_time_min", 1.5, "traverse_time_min");
    refuse(m, "traverse_time_max", 0.5, "traverse_time_max");
    /* Widening a pair is fine, then narrowing past the other end is not. */
    CHECK_OK(rover_model_set(m, "picture_time_max", 2.0));
    CHECK_OK(rover_model_set(m, "picture_time_min", 2.0));
    refuse(m, "picture_time_min", nextafter(2.0, 3.0), "picture_time_min");
    refuse(m, "picture_time_max", nextafter(2.0, 1.0), "picture_time_max");

    /* battery_initial <= battery_capacity (10). */
    CHECK_OK(rover_model_set(m, "battery_initial", 10.0));
    refuse(m, "battery_initial", 10.5, "battery_initial");
    refuse(m, "battery_initial", nextafter(10.0, 11.0), "battery_initial");
    refuse(m, "battery_capacity", 9.5, "battery_capacity");

    /* traverse_energy_rate * traverse_time_max <= battery_capacity (1 * 1 <= 10). */
    CHECK_OK(rover_model_set(m, "traverse_energy_rate", 10.0)); /* 10 * 1 = 10: allowed */
    refuse(m, "traverse_energy_rate", 10.5, "traverse_energy_rate");
    refuse(m, "traverse_time_max", 1.25, "traverse_time_max");
    CHECK_OK(rover_model_set(m, "traverse_energy_rate", 1.0));
    CHECK_OK(rover_model_set(m, "traverse_time_max", 10.0)); /* 1 * 10 = 10: allowed */
    refuse(m, "traverse_time_max", 10.5, "traverse_time_max");
    refuse(m, "traverse_energy_rate", 1.25, "traverse_energy_rate");
    refuse(m, "battery_capacity", 9.0, "battery_capacity");
    CHECK_OK(rover_model_set(m, "traverse_time_max", 1.0));

    /* An action whose energy exceeds the capacity could never start (docs/model.md). */
    refuse(m, "picture_energy", 10.5, "picture_energy");
    refuse(m, "spectrometer_energy", nextafter(10.0, 11.0), "spectrometer_energy");
    CHECK_OK(rover_model_set(m, "spectrometer_energy", 10.0));
    refuse(m, "battery_capacity", 9.75, "battery_capacity");

    /* The same rules hold for documents. */
    rover_model *out = (rover_model *)&out;
    const char *doc = "{\"battery_capacity\": 5, \"battery_initial\": 6, \"traverse_energy_rate\": 1,"
                      " \"traverse_time_max\": 1, \"traverse_time_min\": 0.5}";
    EXPECT_ERROR(rover_model_create_from_json(&out, doc, strlen(doc)), ROVER_E_INVALID_ARGUMENT, "battery_initial");
    assert_true(out == (rover_model *)&out);
    rover_model_destroy(m);
}

static void json_round_trip_is_exact(void **state) {
    (void)state;
    /* Awkward values: shortest round-trip text must reproduce every bit. */
    rover_model *m = TEST_MODEL({"day_length", 0.1 + 0.2 + 10.0}, {"battery_capacity", 10.0 / 3.0 * 2.0},
                                {"battery_initial", nextafter(1.0, 2.0)}, {"picture_energy", 1.0 / 3.0},
                                {"picture_storage_probability", 0.1}, {"spectrometer_success_hard", 1e-300},
                                {"wait_recharge_rate", 123.456789012345678}, {"traverse_energy_rate", 1.0 / 7.0},
                                {"reward_pictures2_spectrometer1", 999.99999999999989});
    char *a = test_model_json(m);
    rover_model *m2 = (rover_model *)&m2;
    CHECK_OK(rover_model_create_from_json(&m2, a, strlen(a)));
    char *b = test_model_json(m2);
    assert_string_equal(a, b);
    assert_true(test_fingerprint(m) == test_fingerprint(m2));
    for (size_t i = 0; i < rover_model_param_count(); ++i) {
        const char *name;
        double x, y;
        CHECK_OK(rover_model_param_info(i, &name, NULL, NULL, NULL, NULL));
        CHECK_OK(rover_model_get(m, name, &x));
        CHECK_OK(rover_model_get(m2, name, &y));
        assert_memory_equal(&x, &y, sizeof x);
    }
    /* A third generation is identical too, and the dump of defaults round-trips. */
    rover_model *m3 = NULL;
    CHECK_OK(rover_model_create_from_json(&m3, b, strlen(b)));
    char *c = test_model_json(m3);
    assert_string_equal(a, c);
    rover_model *d = NULL, *d2 = NULL;
    CHECK_OK(rover_model_create(&d));
    char *dj = test_model_json(d);
    CHECK_OK(rover_model_create_from_json(&d2, dj, strlen(dj)));
    char *dj2 = test_model_json(d2);
    assert_string_equal(dj, dj2);
    assert_true(test_fingerprint(d) == test_fingerprint(d2));
    /* An empty object keeps every default. */
    rover_model *e = NULL;
    CHECK_OK(rover_model_create_from_json(&e, "{}", 2));
    assert_true(test_fingerprint(e) == test_fingerprint(d));
    /* A partial document keeps the defaults of the parameters it does not name. */
    rover_model *part = NULL;
    const char *pdoc = "{\"picture_energy\": 0.125}";
    CHECK_OK(rover_model_create_from_json(&part, pdoc, strlen(pdoc)));
    CHECK_OK(rover_model_set(d, "picture_energy", 0.125));
    assert_true(test_fingerprint(part) == test_fingerprint(d));
    free(a);
    free(b);
    free(c);
    free(dj);
    free(dj2);
    rover_model_destroy(m);
    rover_model_destroy(m2);
    rover_model_destroy(m3);
    rover_model_destroy(d);
    rover_model_destroy(d2);
    rover_model_destroy(e);
    rover_model_destroy(part);
}

static void fingerprint_tracks_values(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_model *same = test_model();
    uint64_t fp = test_fingerprint(m);
    assert_true(test_fingerprint(same) == fp);
    /* Each parameter, changed alone, changes the fingerprint; changing it back restores it. */
    for (size_t i = 0; i < TEST_BASE_COUNT; ++i) {
        const char *name = TEST_BASE[i].name;
        double v = TEST_BASE[i].value;
        double lo, hi;
        int is_int;
        size_t idx;
        for (idx = 0; idx < rover_model_param_count(); ++idx) {
            const char *nm;
            CHECK_OK(rover_model_param_info(idx, &nm, NULL, &lo, &hi, &is_int));
            if (strcmp(nm, name) == 0) break;
        }
        /* The smallest possible change: one unit, or one ulp up (else down). */
        double nv = is_int ? (v + 1 <= hi ? v + 1 : v - 1) : nextafter(v, INFINITY);
        test_kv kv = {name, nv};
        rover_model *c = test_model_kv_try(&kv, 1);
        if (!c && !is_int) {
            kv.value = nv = nextafter(v, -INFINITY);
            c = test_model_kv_try(&kv, 1);
        }
        assert_non_null(c);
        if (test_fingerprint(c) == fp) {
            print_error("changing %s from %g to %g kept the fingerprint\n", name, v, nv);
            fail();
        }
        rover_model_destroy(c);
    }
    CHECK_OK(rover_model_set(same, "wait_time", 0.5));
    assert_true(test_fingerprint(same) != fp);
    CHECK_OK(rover_model_set(same, "wait_time", 0.25));
    assert_true(test_fingerprint(same) == fp);
    /* The order of the keys in a document does not matter. */
    rover_model *r1 = NULL, *r2 = NULL;
    const char *d1 = "{\"wait_time\": 0.5, \"picture_energy\": 0.25}";
    const char *d2 = "{\"picture_energy\": 0.25, \"wait_time\": 0.5}";
    CHECK_OK(rover_model_create_from_json(&r1, d1, strlen(d1)));
    CHECK_OK(rover_model_create_from_json(&r2, d2, strlen(d2)));
    assert_true(test_fingerprint(r1) == test_fingerprint(r2));
    /* A clone has the same fingerprint and is independent. */
    rover_model *cl = NULL;
    CHECK_OK(rover_model_clone(&cl, m));
    assert_true(test_fingerprint(cl) == fp);
    CHECK_OK(rover_model_set(cl, "day_length", 13.0));
    assert_true(test_fingerprint(m) == fp);
    double v;
    CHECK_OK(rover_model_get(m, "day_length", &v));
    CHECK_DBL_EQ(v, 12.0);
    rover_model_destroy(cl);
    rover_model_destroy(r1);
    rover_model_destroy(r2);
    rover_model_destroy(m);
    rover_model_destroy(same);
}

static void to_json_buffer_protocol(void **state) {
    (void)state;
    rover_model *m = test_model();
    size_t need = 0;
    CHECK_OK(rover_model_to_json(m, NULL, 0, &need));
    assert_true(need > 2);
    char *buf = malloc(need + 16);
    assert_non_null(buf);
    /* Too small: untouched, needed reported. */
    memset(buf, 'X', need + 16);
    size_t need2 = 0;
    EXPECT_ERROR(rover_model_to_json(m, buf, need - 1, &need2), ROVER_E_INVALID_ARGUMENT, "rover_model_to_json");
    assert_int_equal(need2, need);
    for (size_t i = 0; i < need + 16; ++i) assert_int_equal(buf[i], 'X');
    EXPECT_STATUS(rover_model_to_json(m, buf, 0, NULL), ROVER_E_INVALID_ARGUMENT);
    for (size_t i = 0; i < need + 16; ++i) assert_int_equal(buf[i], 'X');
    /* Exactly enough. */
    CHECK_OK(rover_model_to_json(m, buf, need, NULL));
    assert_int_equal(strlen(buf), need - 1);
    assert_int_equal(buf[need], 'X');
    /* Both NULL, NULL model. */
    EXPECT_STATUS(rover_model_to_json(m, NULL, 0, NULL), ROVER_E_INVALID_ARGUMENT);
    EXPECT_ERROR(rover_model_to_json(NULL, buf, need, &need2), ROVER_E_INVALID_ARGUMENT, "model");
    /* The document names its format and version. */
    assert_non_null(strstr(buf, "\"format\""));
    assert_non_null(strstr(buf, "rover-mdp/params"));
    assert_non_null(strstr(buf, "\"version\""));
    free(buf);
    rover_model_destroy(m);
}

/* A document need not be NUL-terminated: only len bytes are read. */
static void json_length_is_respected(void **state) {
    (void)state;
    const char *doc = "{\"wait_time\": 0.5}";
    size_t len = strlen(doc);
    char *buf = malloc(len + 8);
    memcpy(buf, doc, len);
    memcpy(buf + len, "garbage!", 8); /* no terminator */
    rover_model *m = NULL;
    CHECK_OK(rover_model_create_from_json(&m, buf, len));
    double v;
    CHECK_OK(rover_model_get(m, "wait_time", &v));
    CHECK_DBL_EQ(v, 0.5);
    rover_model_destroy(m);
    /* Cutting the same bytes short is a parse error. */
    m = (rover_model *)&m;
    EXPECT_ERROR(rover_model_create_from_json(&m, buf, len - 1), ROVER_E_PARSE, "rover_model_create_from_json");
    assert_true(m == (rover_model *)&m);
    EXPECT_STATUS(rover_model_create_from_json(&m, buf, 0), ROVER_E_PARSE);
    EXPECT_ERROR(rover_model_create_from_json(&m, NULL, 10), ROVER_E_INVALID_ARGUMENT, "json");
    EXPECT_ERROR(rover_model_create_from_json(NULL, buf, len), ROVER_E_INVALID_ARGUMENT, "out");
    assert_true(m == (rover_model *)&m);
    free(buf);
}

static void parse_fails(const char *doc, int status, const char *what) {
    rover_model *m = (rover_model *)&doc; /* sentinel */
    EXPECT_ERROR(rover_model_create_from_json(&m, doc, strlen(doc)), status, what);
    assert_true(m == (rover_model *)&doc);
}

static void json_errors(void **state) {
    (void)state;
    /* Unknown keys, naming the key. */
    parse_fails("{\"day_lenght\": 12}", ROVER_E_PARSE, "day_lenght");
    parse_fails("{\"wait_time\": 0.5, \"Wait_Time\": 0.5}", ROVER_E_PARSE, "Wait_Time");
    parse_fails("{\"\": 1}", ROVER_E_PARSE, "unknown");
    /* Malformed JSON, with the position of the problem: byte 19 is the second comma. */
    parse_fails("{\"day_length\": 12,,}", ROVER_E_PARSE, "19");
    parse_fails("{\"day_length\": 12", ROVER_E_PARSE, "invalid JSON");
    parse_fails("{\"day_length\": 12} trailing", ROVER_E_PARSE, "invalid JSON");
    parse_fails("{'day_length': 12}", ROVER_E_PARSE, "invalid JSON");
    parse_fails("{\"day_length\": NaN}", ROVER_E_PARSE, "invalid JSON");
    parse_fails("{\"day_length\": 0x10}", ROVER_E_PARSE, "invalid JSON");
    parse_fails("   ", ROVER_E_PARSE, "invalid JSON");
    /* A multi-line document: the message carries the line. */
    parse_fails("{\n \"day_length\": 12,\n \"wait_time\": ]\n}", ROVER_E_PARSE, "line 3");
    /* Not an object. */
    parse_fails("[]", ROVER_E_PARSE, "object");
    parse_fails("12", ROVER_E_PARSE, "object");
    parse_fails("\"day_length\"", ROVER_E_PARSE, "object");
    parse_fails("null", ROVER_E_PARSE, "object");
    /* Wrong types of values, naming the key. */
    parse_fails("{\"day_length\": \"12\"}", ROVER_E_PARSE, "day_length");
    parse_fails("{\"day_length\": true}", ROVER_E_PARSE, "day_length");
    parse_fails("{\"day_length\": null}", ROVER_E_PARSE, "day_length");
    parse_fails("{\"day_length\": [12]}", ROVER_E_PARSE, "day_length");
    parse_fails("{\"day_length\": {\"value\": 12}}", ROVER_E_PARSE, "day_length");
    /* Values that parse but are invalid: named, with their range. */
    parse_fails("{\"day_length\": -1}", ROVER_E_INVALID_ARGUMENT, "day_length");
    parse_fails("{\"storage_capacity\": 2.5}", ROVER_E_INVALID_ARGUMENT, "storage_capacity");
    parse_fails("{\"picture_storage_probability\": 1.0000001}", ROVER_E_INVALID_ARGUMENT,
                "picture_storage_probability");
    /* A number too large for a double is refused one way or the other. */
    {
        rover_model *m = (rover_model *)&m;
        const char *doc = "{\"day_length\": 1e999}";
        int rc = rover_model_create_from_json(&m, doc, strlen(doc));
        if (rc != ROVER_E_PARSE && rc != ROVER_E_INVALID_ARGUMENT) {
            print_error("1e999: %s: %s\n", rover_status_name(rc), rover_last_error());
            fail();
        }
        const char *msg = rover_last_error();
        assert_true(strstr(msg, "1e999") != NULL || strstr(msg, "day_length") != NULL);
        assert_true(m == (rover_model *)&m);
    }
    /* "format" and "version". */
    const char *ok1 = "{\"format\": \"rover-mdp/params\", \"version\": 1, \"wait_time\": 0.5}";
    rover_model *m = NULL;
    CHECK_OK(rover_model_create_from_json(&m, ok1, strlen(ok1)));
    rover_model_destroy(m);
    parse_fails("{\"format\": \"rover-mdp/policy\"}", ROVER_E_PARSE, "format");
    parse_fails("{\"format\": \"rover-mdp/params \"}", ROVER_E_PARSE, "format");
    parse_fails("{\"format\": 1}", ROVER_E_PARSE, "format");
    parse_fails("{\"format\": null}", ROVER_E_PARSE, "format");
    parse_fails("{\"version\": 2}", ROVER_E_PARSE, "version");
    parse_fails("{\"version\": 0}", ROVER_E_PARSE, "version");
    parse_fails("{\"version\": -1}", ROVER_E_PARSE, "version");
    parse_fails("{\"version\": \"1\"}", ROVER_E_PARSE, "version");
    parse_fails("{\"version\": 1.5}", ROVER_E_PARSE, "version");
    /* Deep nesting is refused before anything is built. */
    {
        size_t depth = 100000;
        char *doc = malloc(2 * depth + 32);
        size_t p = 0;
        p += (size_t)sprintf(doc, "{\"day_length\": ");
        for (size_t i = 0; i < depth; ++i) doc[p++] = '[';
        for (size_t i = 0; i < depth; ++i) doc[p++] = ']';
        doc[p++] = '}';
        doc[p] = '\0';
        parse_fails(doc, ROVER_E_PARSE, "nesting");
        free(doc);
    }
}

static void size_limit(void **state) {
    (void)state;
    /* 16 MiB is the documented file limit of the library (kMaxFileBytes). */
    size_t len = 16u * 1024u * 1024u + 1u;
    char *doc = malloc(len);
    assert_non_null(doc);
    memset(doc, ' ', len);
    doc[0] = '{';
    doc[len - 1] = '}';
    rover_model *m = (rover_model *)&m;
    EXPECT_ERROR(rover_model_create_from_json(&m, doc, len), ROVER_E_LIMIT, "limit");
    assert_true(m == (rover_model *)&m);
    /* One byte less is a valid (empty) document. */
    doc[len - 2] = '}';
    CHECK_OK(rover_model_create_from_json(&m, doc, len - 1));
    rover_model_destroy(m);

    char dir[4096], path[4200];
    test_mkdtemp(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/big.json", dir);
    doc[len - 2] = ' ';
    test_write_file(path, doc, len);
    m = (rover_model *)&m;
    EXPECT_ERROR(rover_model_create_from_file(&m, path), ROVER_E_LIMIT, "big.json");
    assert_true(m == (rover_model *)&m);
    free(doc);
    test_rmdir(dir);
}

static void files(void **state) {
    (void)state;
    char dir[4096], path[4200], missing[4200], bad[4200];
    test_mkdtemp(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/model.json", dir);
    snprintf(missing, sizeof missing, "%s/no-such-file.json", dir);
    snprintf(bad, sizeof bad, "%s/bad.json", dir);

    rover_model *m = TEST_MODEL({"wait_time", 0.375}, {"day_length", 11.0});
    CHECK_OK(rover_model_save(m, path));
    rover_model *back = (rover_model *)&back;
    CHECK_OK(rover_model_create_from_file(&back, path));
    assert_true(test_fingerprint(back) == test_fingerprint(m));
    /* The file holds exactly the dump. */
    char *text = test_read_file(path, NULL);
    char *dump = test_model_json(m);
    assert_string_equal(text, dump);
    free(text);
    free(dump);
    rover_model_destroy(back);

    rover_model *out = (rover_model *)&out;
    EXPECT_ERROR(rover_model_create_from_file(&out, missing), ROVER_E_IO, "no-such-file.json");
    EXPECT_MESSAGE_HAS("rover_model_create_from_file");
    assert_true(out == (rover_model *)&out);
    /* A directory is not a readable file. */
    EXPECT_ERROR(rover_model_create_from_file(&out, dir), ROVER_E_IO, dir);
    assert_true(out == (rover_model *)&out);
    /* Bad content: the message names the file and the problem. */
    test_write_text(bad, "{\"day_length\": 12, \"bogus\": 1}");
    EXPECT_ERROR(rover_model_create_from_file(&out, bad), ROVER_E_PARSE, "bad.json");
    EXPECT_MESSAGE_HAS("bogus");
    test_write_text(bad, "{\"day_length\": 0}");
    EXPECT_ERROR(rover_model_create_from_file(&out, bad), ROVER_E_INVALID_ARGUMENT, "bad.json");
    EXPECT_MESSAGE_HAS("day_length");
    test_write_text(bad, "");
    EXPECT_ERROR(rover_model_create_from_file(&out, bad), ROVER_E_PARSE, "bad.json");
    assert_true(out == (rover_model *)&out);
    EXPECT_ERROR(rover_model_create_from_file(&out, NULL), ROVER_E_INVALID_ARGUMENT, "path");
    EXPECT_ERROR(rover_model_save(m, NULL), ROVER_E_INVALID_ARGUMENT, "path");
    EXPECT_ERROR(rover_model_save(NULL, path), ROVER_E_INVALID_ARGUMENT, "model");
    rover_model_destroy(m);
    test_rmdir(dir);
}

typedef struct save_args {
    const rover_model *m;
    const char *path;
} save_args;

static int save_model(void *arg) {
    save_args *a = arg;
    return rover_model_save(a->m, a->path);
}

static void save_is_atomic(void **state) {
    (void)state;
    char dir[4096], path[4200], nodir[4200], sub[4200];
    test_mkdtemp(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/model.json", dir);
    rover_model *a = TEST_MODEL({"wait_time", 0.5});
    rover_model *b = TEST_MODEL({"wait_time", 0.75});
    CHECK_OK(rover_model_save(a, path));
    /* Saving over an existing good file replaces it whole, leaving nothing else. */
    CHECK_OK(rover_model_save(b, path));
    char *text = test_read_file(path, NULL);
    char *dump = test_model_json(b);
    assert_string_equal(text, dump);
    free(text);
    free(dump);
    assert_int_equal(test_dir_entries(dir), 1);

    /* A save that fails half-way (the file size limit stops the write): ROVER_E_IO, the
       good file intact, no temporary file left. */
    {
        rover_model *c = TEST_MODEL({"wait_time", 0.125}, {"day_length", 11.5});
        save_args args = {c, path};
        rover_clear_error();
        int rc = test_with_file_size_limit(64, save_model, &args);
        EXPECT_STATUS(rc, ROVER_E_IO);
        EXPECT_MESSAGE_HAS("rover_model_save");
        char *kept = test_read_file(path, NULL);
        char *want = test_model_json(b);
        assert_string_equal(kept, want);
        free(kept);
        free(want);
        assert_int_equal(test_dir_entries(dir), 1);
        rover_model_destroy(c);
    }

    /* Into a directory that does not exist: ROVER_E_IO, nothing created anywhere. */
    snprintf(nodir, sizeof nodir, "%s/missing-dir/model.json", dir);
    EXPECT_ERROR(rover_model_save(a, nodir), ROVER_E_IO, "missing-dir");
    EXPECT_MESSAGE_HAS("rover_model_save");
    assert_int_equal(test_dir_entries(dir), 1);

    /* Onto a path that is a directory: the rename fails, the temporary file is removed. */
    snprintf(sub, sizeof sub, "%s/subdir", dir);
    assert_int_equal(mkdir(sub, 0777), 0);
    char inner[4300];
    snprintf(inner, sizeof inner, "%s/keep", sub);
    test_write_text(inner, "x");
    EXPECT_ERROR(rover_model_save(a, sub), ROVER_E_IO, "subdir");
    assert_int_equal(test_dir_entries(dir), 2); /* model.json and subdir only */
    assert_int_equal(test_dir_entries(sub), 1);
    /* The good file is still the last good save. */
    rover_model *back = NULL;
    CHECK_OK(rover_model_create_from_file(&back, path));
    assert_true(test_fingerprint(back) == test_fingerprint(b));
    rover_model_destroy(back);
    unlink(inner);
    rmdir(sub);
    rover_model_destroy(a);
    rover_model_destroy(b);
    test_rmdir(dir);
}

/* Objects take a snapshot: changing or destroying the model later does not affect them. */
static void objects_snapshot_the_model(void **state) {
    (void)state;
    rover_model *m = test_model();
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 1));
    CHECK_OK(rover_model_set(m, "day_length", 6.0));
    CHECK_OK(rover_model_set(m, "battery_initial", 3.0));
    CHECK_OK(rover_sim_reset(sim, 1, 0));
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_TIME), 12.0);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_BATTERY), 10.0);
    rover_sim *sim2 = NULL;
    CHECK_OK(rover_sim_create(&sim2, m, 1));
    CHECK_DBL_EQ(test_obs_get(sim2, ROVER_OBS_TIME), 6.0);
    CHECK_DBL_EQ(test_obs_get(sim2, ROVER_OBS_BATTERY), 3.0);
    rover_model_destroy(m);
    test_step(sim, ROVER_ACTION_PICTURE, 0);
    CHECK_DBL_EQ(test_obs_get(sim, ROVER_OBS_TIME), 11.5);
    rover_sim_destroy(sim);
    rover_sim_destroy(sim2);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(defaults_create),
        cmocka_unit_test(param_info_table),
        cmocka_unit_test(explicit_test_model_is_complete),
        cmocka_unit_test(get_set_each_parameter),
        cmocka_unit_test(invalid_values_refused),
        cmocka_unit_test(consistency_rules),
        cmocka_unit_test(json_round_trip_is_exact),
        cmocka_unit_test(fingerprint_tracks_values),
        cmocka_unit_test(to_json_buffer_protocol),
        cmocka_unit_test(json_length_is_respected),
        cmocka_unit_test(json_errors),
        cmocka_unit_test(size_limit),
        cmocka_unit_test(files),
        cmocka_unit_test(save_is_atomic),
        cmocka_unit_test(objects_snapshot_the_model),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
