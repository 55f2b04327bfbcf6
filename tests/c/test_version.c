/* Versions, status names and the last-error message. */
#include "test_common.h"

#include <limits.h>

static void version_queries_agree_with_headers(void **state) {
    (void)state;
    assert_int_equal(rover_version_number(), ROVER_VERSION_NUMBER);
    assert_int_equal(ROVER_VERSION_NUMBER,
                     ROVER_VERSION_MAJOR * 10000 + ROVER_VERSION_MINOR * 100 + ROVER_VERSION_PATCH);
    assert_non_null(rover_version_string());
    assert_string_equal(rover_version_string(), ROVER_VERSION_STRING);
    assert_int_equal(rover_abi_version(), ROVER_ABI_VERSION);

    /* The string spells the same three numbers. */
    unsigned major = 99999, minor = 99999, patch = 99999;
    char tail = 0;
    assert_int_equal(sscanf(rover_version_string(), "%u.%u.%u%c", &major, &minor, &patch, &tail), 3);
    assert_int_equal(major, ROVER_VERSION_MAJOR);
    assert_int_equal(minor, ROVER_VERSION_MINOR);
    assert_int_equal(patch, ROVER_VERSION_PATCH);
    assert_int_equal(rover_version_number(), major * 10000u + minor * 100u + patch);
}

static void check_version_accepts_own_headers(void **state) {
    (void)state;
    CHECK_OK(ROVER_CHECK_VERSION());
    CHECK_OK(rover_check_version(ROVER_ABI_VERSION, ROVER_VERSION_NUMBER));
    /* Headers of an older release of the same ABI are served. */
    if (ROVER_VERSION_NUMBER > 0) CHECK_OK(rover_check_version(ROVER_ABI_VERSION, ROVER_VERSION_NUMBER - 1));
    CHECK_OK(rover_check_version(ROVER_ABI_VERSION, 0));
}

static void check_version_mismatch(void **state) {
    (void)state;
    char lib_number[32], lib_abi[32];
    snprintf(lib_number, sizeof lib_number, "%u", (unsigned)ROVER_VERSION_NUMBER);
    snprintf(lib_abi, sizeof lib_abi, "%u", (unsigned)ROVER_ABI_VERSION);

    /* Another ABI major, in either direction. */
    EXPECT_ERROR(rover_check_version(ROVER_ABI_VERSION + 1, ROVER_VERSION_NUMBER), ROVER_E_MISMATCH,
                 "rover_check_version");
    EXPECT_MESSAGE_HAS(lib_number);
    char other_abi[32];
    snprintf(other_abi, sizeof other_abi, "ABI %u", (unsigned)(ROVER_ABI_VERSION + 1));
    EXPECT_MESSAGE_HAS(other_abi);
    EXPECT_ERROR(rover_check_version(ROVER_ABI_VERSION - 1, ROVER_VERSION_NUMBER), ROVER_E_MISMATCH,
                 "rover_check_version");

    /* Headers newer than the library: functions may be missing. */
    char newer[32];
    snprintf(newer, sizeof newer, "%u", (unsigned)(ROVER_VERSION_NUMBER + 1));
    EXPECT_ERROR(rover_check_version(ROVER_ABI_VERSION, ROVER_VERSION_NUMBER + 1), ROVER_E_MISMATCH, newer);
    EXPECT_MESSAGE_HAS(lib_number);
    EXPECT_ERROR(rover_check_version(ROVER_ABI_VERSION, UINT32_MAX), ROVER_E_MISMATCH, "rover_check_version");
}

static void status_names(void **state) {
    (void)state;
    static const struct {
        int code;
        const char *name;
    } names[] = {
        {ROVER_OK, "ROVER_OK"},
        {ROVER_E_INVALID_ARGUMENT, "ROVER_E_INVALID_ARGUMENT"},
        {ROVER_E_PARSE, "ROVER_E_PARSE"},
        {ROVER_E_IO, "ROVER_E_IO"},
        {ROVER_E_NO_MEMORY, "ROVER_E_NO_MEMORY"},
        {ROVER_E_MISMATCH, "ROVER_E_MISMATCH"},
        {ROVER_E_STATE, "ROVER_E_STATE"},
        {ROVER_E_CANCELLED, "ROVER_E_CANCELLED"},
        {ROVER_E_CALLBACK, "ROVER_E_CALLBACK"},
        {ROVER_E_LIMIT, "ROVER_E_LIMIT"},
        {ROVER_E_INTERNAL, "ROVER_E_INTERNAL"},
    };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        assert_non_null(rover_status_name(names[i].code));
        assert_string_equal(rover_status_name(names[i].code), names[i].name);
    }
    /* The codes themselves are part of the ABI. */
    assert_int_equal(ROVER_OK, 0);
    assert_int_equal(ROVER_E_INVALID_ARGUMENT, -1);
    assert_int_equal(ROVER_E_PARSE, -2);
    assert_int_equal(ROVER_E_IO, -3);
    assert_int_equal(ROVER_E_NO_MEMORY, -4);
    assert_int_equal(ROVER_E_MISMATCH, -5);
    assert_int_equal(ROVER_E_STATE, -6);
    assert_int_equal(ROVER_E_CANCELLED, -7);
    assert_int_equal(ROVER_E_CALLBACK, -8);
    assert_int_equal(ROVER_E_LIMIT, -9);
    assert_int_equal(ROVER_E_INTERNAL, -100);

    const int unknown[] = {1, 2, -10, -11, -99, -101, 100, INT_MAX, INT_MIN};
    for (size_t i = 0; i < sizeof unknown / sizeof unknown[0]; ++i) {
        assert_string_equal(rover_status_name(unknown[i]), "ROVER_E_UNKNOWN");
    }
}

static void last_error_is_never_null(void **state) {
    (void)state;
    assert_non_null(rover_last_error());
    rover_clear_error();
    assert_non_null(rover_last_error());
    assert_string_equal(rover_last_error(), "");

    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    assert_non_null(rover_last_error()); /* after a success: unspecified content, but a string */
    double v;
    EXPECT_STATUS(rover_model_get(m, "no_such_parameter", &v), ROVER_E_INVALID_ARGUMENT);
    assert_non_null(rover_last_error());
    assert_true(strlen(rover_last_error()) > 0);
    rover_clear_error();
    assert_string_equal(rover_last_error(), "");
    rover_model_destroy(m);
}

/* Every failure message names the function and the offending argument. */
static void last_error_names_function_and_argument(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    double v = 0.0;

    EXPECT_ERROR(rover_model_create(NULL), ROVER_E_INVALID_ARGUMENT, "rover_model_create");
    EXPECT_MESSAGE_HAS("'out'");
    EXPECT_ERROR(rover_model_get(NULL, "day_length", &v), ROVER_E_INVALID_ARGUMENT, "rover_model_get");
    EXPECT_MESSAGE_HAS("'model'");
    EXPECT_ERROR(rover_model_get(m, "day_length", NULL), ROVER_E_INVALID_ARGUMENT, "rover_model_get");
    EXPECT_MESSAGE_HAS("'out'");
    EXPECT_ERROR(rover_model_get(m, NULL, &v), ROVER_E_INVALID_ARGUMENT, "rover_model_get");
    EXPECT_MESSAGE_HAS("'name'");
    EXPECT_ERROR(rover_model_set(m, "day_lenght", 12.0), ROVER_E_INVALID_ARGUMENT, "rover_model_set");
    EXPECT_MESSAGE_HAS("day_lenght");
    EXPECT_ERROR(rover_model_set(m, "day_length", NAN), ROVER_E_INVALID_ARGUMENT, "rover_model_set");
    EXPECT_MESSAGE_HAS("day_length");

    rover_sim *sim = NULL;
    EXPECT_ERROR(rover_sim_create(&sim, NULL, 1), ROVER_E_INVALID_ARGUMENT, "rover_sim_create");
    EXPECT_MESSAGE_HAS("'model'");
    assert_null(sim);
    CHECK_OK(rover_sim_create(&sim, m, 1));
    EXPECT_ERROR(rover_sim_step(sim, 17, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "rover_sim_step");
    EXPECT_MESSAGE_HAS("17");
    EXPECT_ERROR(rover_sim_decide(sim, 5, NULL, NULL), ROVER_E_INVALID_ARGUMENT, "rover_sim_decide");
    EXPECT_MESSAGE_HAS("5");
    double obs[ROVER_OBS_SIZE];
    EXPECT_ERROR(rover_sim_observe(sim, obs, 3), ROVER_E_INVALID_ARGUMENT, "rover_sim_observe");
    EXPECT_MESSAGE_HAS("len");

    rover_policy *p = NULL;
    EXPECT_ERROR(rover_policy_create_threshold(&p, 11), ROVER_E_INVALID_ARGUMENT, "rover_policy_create_threshold");
    EXPECT_MESSAGE_HAS("threshold");
    rover_abstraction *a = NULL;
    EXPECT_ERROR(rover_abstraction_create(&a, m, 0, 1, 1, 1), ROVER_E_INVALID_ARGUMENT, "rover_abstraction_create");
    EXPECT_MESSAGE_HAS("time_bins");
    CHECK_OK(rover_policy_create_threshold(&p, 4));
    rover_summary s;
    EXPECT_ERROR(rover_evaluate(m, p, 0, 1, 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT, "rover_evaluate");
    EXPECT_MESSAGE_HAS("episodes");
    EXPECT_ERROR(rover_evaluate(m, p, 10, 1, ROVER_MAX_THREADS + 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT,
                 "rover_evaluate");
    EXPECT_MESSAGE_HAS("threads");
    EXPECT_ERROR(rover_evaluate(m, NULL, 10, 1, 1, &s, NULL, 0), ROVER_E_INVALID_ARGUMENT, "rover_evaluate");
    EXPECT_MESSAGE_HAS("'policy'");

    rover_policy_destroy(p);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* The message is "<function>: <reason>" (docs/c-api.md). */
static void message_format(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    EXPECT_STATUS(rover_model_set(m, "no_such", 1.0), ROVER_E_INVALID_ARGUMENT);
    assert_true(strncmp(rover_last_error(), "rover_model_set: ", 17) == 0);
    assert_non_null(strstr(rover_last_error(), "no_such"));
    rover_sim *sim = NULL;
    CHECK_OK(rover_sim_create(&sim, m, 1));
    EXPECT_STATUS(rover_sim_step(sim, 9, NULL, NULL), ROVER_E_INVALID_ARGUMENT);
    assert_true(strncmp(rover_last_error(), "rover_sim_step: ", 16) == 0);
    EXPECT_STATUS(rover_check_version(ROVER_ABI_VERSION + 7, 0), ROVER_E_MISMATCH);
    assert_true(strncmp(rover_last_error(), "rover_check_version: ", 21) == 0);
    rover_summary s;
    EXPECT_STATUS(rover_summarize(NULL, 1, &s), ROVER_E_INVALID_ARGUMENT);
    assert_true(strncmp(rover_last_error(), "rover_summarize: ", 17) == 0);
    rover_sim_destroy(sim);
    rover_model_destroy(m);
}

/* A message longer than the library's buffer is cut, never overflows. */
static void long_messages_are_truncated_safely(void **state) {
    (void)state;
    rover_model *m = NULL;
    CHECK_OK(rover_model_create(&m));
    size_t n = 100000;
    char *name = malloc(n + 1);
    assert_non_null(name);
    memset(name, 'x', n);
    name[n] = '\0';
    EXPECT_ERROR(rover_model_set(m, name, 1.0), ROVER_E_INVALID_ARGUMENT, "rover_model_set");
    size_t len = strlen(rover_last_error());
    assert_true(len > 100);
    assert_true(len < n);
    free(name);
    rover_model_destroy(m);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(version_queries_agree_with_headers),
        cmocka_unit_test(check_version_accepts_own_headers),
        cmocka_unit_test(check_version_mismatch),
        cmocka_unit_test(status_names),
        cmocka_unit_test(last_error_is_never_null),
        cmocka_unit_test(last_error_names_function_and_argument),
        cmocka_unit_test(message_format),
        cmocka_unit_test(long_messages_are_truncated_safely),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
