/**
 * @file model.h
 * @brief The rover model: the parameter set that defines the MDP.
 *
 * A model handle holds one validated parameter set (see docs/model.md for
 * every parameter, its unit, range and default). Simulators, policies,
 * learners and evaluations take a snapshot of the parameters when they are
 * created, so changing a model later never changes an object already made
 * from it.
 *
 * Thread safety: a model may be read (get, to_json, fingerprint, and used to
 * create other objects) from any number of threads at once. A setter must not
 * run concurrently with any other use of the same handle.
 */
#ifndef ROVER_MDP_MODEL_H
#define ROVER_MDP_MODEL_H

#include "rover-mdp/common.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque model handle. */
typedef struct rover_model rover_model;

/**
 * @brief Create a model with the built-in default parameters.
 * @param[out] out Receives the new handle, owned by the caller (release it
 *                 with rover_model_destroy()). Untouched on failure.
 * @return ROVER_OK, ROVER_E_INVALID_ARGUMENT or ROVER_E_NO_MEMORY.
 */
ROVER_API int rover_model_create(rover_model **out);

/**
 * @brief Create a model from a JSON parameter document held in memory.
 *
 * The document is an object of parameter names to numbers (see
 * docs/model.md). Parameters it does not name keep their defaults; an
 * unknown key is an error (a misspelt name must not be silently ignored).
 * An optional "format" key must equal "rover-mdp/params" and an optional
 * "version" key must equal 1.
 *
 * @param[out] out Receives the new handle, owned by the caller. Untouched on failure.
 * @param json The document; it need not be NUL-terminated.
 * @param len Its length in bytes.
 * @return ROVER_OK; ROVER_E_PARSE (message gives the byte position or the
 *         key); ROVER_E_INVALID_ARGUMENT (message names the parameter, the
 *         value and the allowed range); ROVER_E_LIMIT for a document over
 *         the size limit; ROVER_E_NO_MEMORY.
 */
ROVER_API int rover_model_create_from_json(rover_model **out, const char *json, size_t len);

/**
 * @brief Create a model from a JSON parameter file.
 *
 * Same rules as rover_model_create_from_json(); messages also name the file.
 * @param[out] out Receives the new handle, owned by the caller. Untouched on failure.
 * @param path Path of the file.
 * @return As rover_model_create_from_json(), plus ROVER_E_IO when the file
 *         cannot be read.
 */
ROVER_API int rover_model_create_from_file(rover_model **out, const char *path);

/**
 * @brief Create an independent copy of a model.
 * @param[out] out Receives the copy, owned by the caller. Untouched on failure.
 * @param model The model to copy (borrowed).
 * @return ROVER_OK, ROVER_E_INVALID_ARGUMENT or ROVER_E_NO_MEMORY.
 */
ROVER_API int rover_model_clone(rover_model **out, const rover_model *model);

/**
 * @brief Release a model. Objects created from it stay valid.
 * @param model The handle, or NULL (then nothing happens).
 */
ROVER_API void rover_model_destroy(rover_model *model);

/**
 * @brief Set one parameter by name.
 *
 * The whole parameter set is validated with the new value; if it is refused
 * the model keeps its previous value.
 * @param model The model.
 * @param name Parameter name, such as "spectrometer_success_hard".
 * @param value New value, in the unit given in docs/model.md.
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT for an unknown name or a value
 *         that is not finite, out of range, not an integer where one is
 *         needed, or inconsistent with another parameter (the message says
 *         which).
 */
ROVER_API int rover_model_set(rover_model *model, const char *name, double value);

/**
 * @brief Read one parameter by name.
 * @param model The model.
 * @param name Parameter name.
 * @param[out] out Receives the value. Untouched on failure.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (unknown name, NULL pointer).
 */
ROVER_API int rover_model_get(const rover_model *model, const char *name, double *out);

/**
 * @brief Number of parameters a model has.
 * @return The count; the same for every model of this library version.
 */
ROVER_API size_t rover_model_param_count(void);

/**
 * @brief Describe parameter @p index (0 <= index < rover_model_param_count()).
 *
 * Every output pointer may be NULL when that item is not wanted. The strings
 * are static and owned by the library.
 * @param index Parameter index.
 * @param[out] name Receives the parameter name.
 * @param[out] unit Receives its unit ("h", "Ah", "1", ...).
 * @param[out] min Receives the smallest allowed value.
 * @param[out] max Receives the largest allowed value.
 * @param[out] is_integer Receives 1 if the value must be an integer, else 0.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT (index out of range).
 */
ROVER_API int rover_model_param_info(size_t index, const char **name, const char **unit,
                                     double *min, double *max, int *is_integer);

/**
 * @brief Serialise a model as a JSON document that round-trips exactly.
 *
 * Numbers are written in the shortest form that reads back as the same
 * double, so loading the text gives bit-identical parameters.
 * @param model The model.
 * @param[out] buf Caller-owned buffer, or NULL to ask for the size.
 * @param cap Capacity of @p buf in bytes.
 * @param[out] needed Receives the length of the text plus its NUL terminator
 *                    (may be NULL when @p buf is not NULL).
 * @return ROVER_OK; ROVER_E_INVALID_ARGUMENT when @p buf is too small (the
 *         buffer is then untouched and @p needed holds the size).
 */
ROVER_API int rover_model_to_json(const rover_model *model, char *buf, size_t cap, size_t *needed);

/**
 * @brief Save a model as a JSON parameter file, atomically.
 *
 * The text is written to a temporary file beside @p path, then renamed over
 * it, so a failure never leaves a half-written file in its place.
 * A destination that exists and is not a regular file (a device, FIFO,
 * socket or directory, or a symlink to one) is refused with ROVER_E_IO and
 * left alone; an empty path is ROVER_E_INVALID_ARGUMENT. The temporary file
 * is ".rover-tmp.PID.N.NAME" in the destination's directory (see
 * docs/hardening.md: a process killed during the save leaves it there).
 * @param model The model.
 * @param path Destination path.
 * @return ROVER_OK, ROVER_E_INVALID_ARGUMENT, ROVER_E_LIMIT (the text would
 *         exceed the loaders' file size limit) or ROVER_E_IO.
 */
ROVER_API int rover_model_save(const rover_model *model, const char *path);

/**
 * @brief A 64-bit fingerprint of the parameter values.
 *
 * Equal parameter sets give equal fingerprints on every platform; saved
 * policies carry it so that they are not applied to another model unnoticed.
 * @param model The model.
 * @param[out] out Receives the fingerprint.
 * @return ROVER_OK or ROVER_E_INVALID_ARGUMENT.
 */
ROVER_API int rover_model_fingerprint(const rover_model *model, uint64_t *out);

#ifdef __cplusplus
}
#endif

#endif /* ROVER_MDP_MODEL_H */
