/**
 * @file common.h
 * @brief Export macro, status codes, last-error message and version queries.
 *
 * Every other public header includes this one. See docs/c-api.md for the
 * contract that all public functions follow.
 */
#ifndef ROVER_MDP_COMMON_H
#define ROVER_MDP_COMMON_H

#include <stddef.h>
#include <stdint.h>

#include "rover-mdp/version.h"

/** @cond ROVER_INTERNAL */
#if defined(ROVER_STATIC)
#define ROVER_API
#elif defined(_WIN32)
#if defined(ROVER_BUILDING_LIBRARY)
#define ROVER_API __declspec(dllexport)
#else
#define ROVER_API __declspec(dllimport)
#endif
#elif defined(__GNUC__) && __GNUC__ >= 4
#define ROVER_API __attribute__((visibility("default")))
#else
#define ROVER_API
#endif
/** @endcond */

/**
 * @def ROVER_DEPRECATED(msg)
 * @brief Marks a public declaration as deprecated, so that compilers warn
 *        (with @p msg) where it is used.
 *
 * Written before the declaration:
 * `ROVER_DEPRECATED("use rover_x_new()") ROVER_API int rover_x(void);`.
 * A deprecated function keeps working, with the same ABI, until the next ABI
 * major version removes it (docs/abi.md). Define
 * ROVER_NO_DEPRECATION_WARNINGS before including any rover-mdp header to
 * silence the warnings.
 */
#if defined(ROVER_NO_DEPRECATION_WARNINGS)
#define ROVER_DEPRECATED(msg)
#elif defined(__GNUC__) || defined(__clang__)
#define ROVER_DEPRECATED(msg) __attribute__((deprecated(msg)))
#elif defined(_MSC_VER)
#define ROVER_DEPRECATED(msg) __declspec(deprecated(msg))
#else
#define ROVER_DEPRECATED(msg)
#endif

#ifdef __cplusplus
extern "C" {
#endif

/**
 * @brief Status codes returned by every function that can fail.
 *
 * Zero is success; every error class is negative. New classes may be added
 * within an ABI major version, so treat any unknown negative value as an
 * error. The human-readable reason is in rover_last_error().
 */
typedef enum rover_status {
    ROVER_OK = 0,                   /**< Success. */
    ROVER_E_INVALID_ARGUMENT = -1,  /**< A NULL pointer, out-of-range value or wrong size. */
    ROVER_E_PARSE = -2,             /**< A file or string is not valid JSON or not of the expected shape. */
    ROVER_E_IO = -3,                /**< A file could not be opened, read, written or renamed. */
    ROVER_E_NO_MEMORY = -4,         /**< An allocation failed. */
    ROVER_E_MISMATCH = -5,          /**< Objects do not fit together (abstraction or model fingerprint differ). */
    ROVER_E_STATE = -6,             /**< The object is in a state where the call is not allowed (for example, stepping a finished episode). */
    ROVER_E_CANCELLED = -7,         /**< A user callback asked to stop; the object is intact. */
    ROVER_E_CALLBACK = -8,          /**< A user callback reported an error or returned an invalid value. */
    ROVER_E_LIMIT = -9,             /**< A documented resource limit was exceeded (file size, episode count, table size). */
    ROVER_E_INTERNAL = -100         /**< A bug in the library; please report it with the message. */
} rover_status;

/**
 * @brief The message describing the most recent failure on the calling thread.
 *
 * @return A NUL-terminated string owned by the library, never NULL. It stays
 *         valid until the next call into the library on the same thread.
 *         After a successful call its content is unspecified (it is not
 *         cleared); read it right after a call that returned an error.
 *
 * Thread safety: each thread has its own message.
 */
ROVER_API const char *rover_last_error(void);

/**
 * @brief Clear the calling thread's last-error message to the empty string.
 */
ROVER_API void rover_clear_error(void);

/**
 * @brief The symbolic name of a status code, such as "ROVER_E_PARSE".
 * @param status A value returned by a library function.
 * @return A static string, never NULL; "ROVER_E_UNKNOWN" for unknown codes.
 */
ROVER_API const char *rover_status_name(int status);

/**
 * @brief The release version of the loaded library as a number.
 * @return major * 10000 + minor * 100 + patch, comparable with
 *         ROVER_VERSION_NUMBER from the header an application was built with.
 */
ROVER_API uint32_t rover_version_number(void);

/**
 * @brief The release version of the loaded library as a string.
 * @return A static string such as "1.0.0", never NULL.
 */
ROVER_API const char *rover_version_string(void);

/**
 * @brief The ABI major version of the loaded library (its SONAME suffix).
 * @return The value ROVER_ABI_VERSION had when the library was built.
 */
ROVER_API uint32_t rover_abi_version(void);

/**
 * @brief Check that the loaded library can serve an application built
 *        against the headers of ABI version @p abi_version and release
 *        @p version_number.
 *
 * Call it as ``rover_check_version(ROVER_ABI_VERSION, ROVER_VERSION_NUMBER)``,
 * or use the ROVER_CHECK_VERSION() macro. The library is compatible when its
 * ABI major equals @p abi_version and its release is not older than the
 * headers (functions the headers declare may be missing from an older
 * library).
 *
 * @param abi_version ABI major of the headers the caller was built with.
 * @param version_number Release number of those headers.
 * @return ROVER_OK when compatible, ROVER_E_MISMATCH otherwise (with a message
 *         naming both versions).
 */
ROVER_API int rover_check_version(uint32_t abi_version, uint32_t version_number);

/** Check header/library agreement; evaluates to a rover_status. */
#define ROVER_CHECK_VERSION() rover_check_version(ROVER_ABI_VERSION, ROVER_VERSION_NUMBER)

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_COMMON_H */
