/* Fuzz target (a): the parameter loader.
 *
 * rover_model_create_from_json() over arbitrary bytes (not NUL-terminated).
 * On success the model is dumped, reloaded and dumped again: the reload must
 * succeed, the two dumps must be byte-identical and the parameters and the
 * fingerprint must be the same (the round-trip property of model.h). The
 * dump is also saved and read back through rover_model_create_from_file(). */
#include "fuzz_common.h"

static char *dump(const rover_model *m, size_t *len) {
    size_t need = 0;
    FZ_CHECK(FZ_CALL(rover_model_to_json(m, NULL, 0, &need)) == ROVER_OK, "size query failed");
    FZ_CHECK(need >= 2, "needed = %zu", need);
    char *buf = (char *)malloc(need);
    size_t need2 = 0;
    FZ_CHECK(FZ_CALL(rover_model_to_json(m, buf, need, &need2)) == ROVER_OK, "dump failed");
    FZ_CHECK(need2 == need && strlen(buf) + 1 == need, "dump length %zu / %zu / %zu", strlen(buf), need, need2);

    /* A buffer one byte short is refused and left untouched. */
    char *small = (char *)malloc(need);
    memset(small, 'x', need);
    size_t need3 = 0;
    FZ_CHECK(FZ_CALL(rover_model_to_json(m, small, need - 1, &need3)) == ROVER_E_INVALID_ARGUMENT,
             "short buffer accepted");
    FZ_CHECK(need3 == need, "short buffer: needed %zu, expected %zu", need3, need);
    for (size_t i = 0; i < need; ++i) FZ_CHECK(small[i] == 'x', "short buffer written at %zu", i);
    free(small);
    *len = need - 1;
    return buf;
}

static void same_params(const rover_model *a, const rover_model *b) {
    size_t n = rover_model_param_count();
    for (size_t i = 0; i < n; ++i) {
        const char *name = NULL;
        int integer = 0;
        FZ_CHECK(FZ_CALL(rover_model_param_info(i, &name, NULL, NULL, NULL, &integer)) == ROVER_OK, "info %zu", i);
        double x = 0, y = 0;
        FZ_CHECK(FZ_CALL(rover_model_get(a, name, &x)) == ROVER_OK, "get %s", name);
        FZ_CHECK(FZ_CALL(rover_model_get(b, name, &y)) == ROVER_OK, "get %s", name);
        /* Integer parameters are written as integers, so -0 reads back as 0. */
        if (integer) FZ_CHECK(x == y, "%s: %.17g != %.17g", name, x, y);
        else FZ_CHECK(fz_same_double(x, y), "%s: %.17g and %.17g differ in bits", name, x, y);
    }
    uint64_t fa = 0, fb = 0;
    FZ_CHECK(FZ_CALL(rover_model_fingerprint(a, &fa)) == ROVER_OK, "fingerprint");
    FZ_CHECK(FZ_CALL(rover_model_fingerprint(b, &fb)) == ROVER_OK, "fingerprint");
    FZ_CHECK(fa == fb, "fingerprints differ after a round trip");
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static char sentinel;
    rover_model *m = (rover_model *)&sentinel;
    int rc = FZ_CALL(rover_model_create_from_json(&m, (const char *)data, size));
    if (rc != ROVER_OK) {
        FZ_CHECK(m == (rover_model *)&sentinel, "out written on failure");
        FZ_CHECK(rc == ROVER_E_PARSE || rc == ROVER_E_INVALID_ARGUMENT || rc == ROVER_E_LIMIT,
                 "unexpected status %s", rover_status_name(rc));
        return 0;
    }

    size_t len1 = 0, len2 = 0;
    char *text1 = dump(m, &len1);
    rover_model *m2 = NULL;
    rc = FZ_CALL(rover_model_create_from_json(&m2, text1, len1));
    FZ_CHECK(rc == ROVER_OK, "the dump of an accepted document is refused: %s\n%s", rover_last_error(), text1);
    char *text2 = dump(m2, &len2);
    FZ_CHECK(len1 == len2 && memcmp(text1, text2, len1) == 0, "dump is not stable:\n%s\n---\n%s", text1, text2);
    same_params(m, m2);

    /* The same through a file: save (atomic write) and load. */
    const char *path = fz_path(0, "params.json");
    FZ_CHECK(FZ_CALL(rover_model_save(m, path)) == ROVER_OK, "save: %s", rover_last_error());
    {
        size_t n = 0;
        char *saved = fz_read_file(path, &n);
        FZ_CHECK(saved && n == len1 && memcmp(saved, text1, n) == 0, "saved file differs from the dump");
        free(saved);
    }
    rover_model *m3 = NULL;
    FZ_CHECK(FZ_CALL(rover_model_create_from_file(&m3, path)) == ROVER_OK, "reload from file: %s", rover_last_error());
    same_params(m, m3);

    rover_model *m4 = NULL;
    FZ_CHECK(FZ_CALL(rover_model_clone(&m4, m)) == ROVER_OK, "clone");
    same_params(m, m4);

    unlink(path);
    free(text1);
    free(text2);
    rover_model_destroy(m);
    rover_model_destroy(m2);
    rover_model_destroy(m3);
    rover_model_destroy(m4);
    return 0;
}
