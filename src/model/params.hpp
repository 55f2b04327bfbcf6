// The model's parameter set: names, units, ranges, defaults and validation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "model/params_list.hpp"

namespace rover {

// Index of every parameter, in the order of the list (params_list.hpp),
// which is the order of the JSON dump and of the fingerprint.
enum class P : std::size_t {
#define ROVER_PARAM_ENUM(field, unit, min, max, kind, def, doc) field,
    ROVER_PARAMS(ROVER_PARAM_ENUM)
#undef ROVER_PARAM_ENUM
    count_
};

inline constexpr std::size_t kParamCount = static_cast<std::size_t>(P::count_);
// The parameters of release 1.1, the first kFingerprintCore of the list,
// always enter the fingerprint; one added later enters it only when it
// differs from its default, so that a new parameter (a variant of the model
// whose default is today's behaviour) leaves every existing model's
// fingerprint, and so every file made for it, as it was (docs/formats.md).
inline constexpr std::size_t kFingerprintCore = 28;
static_assert(kParamCount >= kFingerprintCore, "the parameters of release 1.1 stay in the list, first");

struct ParamInfo {
    const char *name;
    const char *unit;
    double min;
    double max;
    bool integer;
    double default_value;
    const char *description;
};

const std::array<ParamInfo, kParamCount> &param_table();

// The C++ type of a parameter of kind REAL or INTEGER in ParamFields.
using ParamREAL = double;
using ParamINTEGER = int;

// Every parameter as a named field of its own type, generated from the list:
// the raw inputs the simulator reads (sim/model.hpp derives from this), so a
// new parameter is usable as model.<field> without further declarations.
struct ParamFields {
#define ROVER_PARAM_FIELD(field, unit, min, max, kind, def, doc) Param##kind field;
    ROVER_PARAMS(ROVER_PARAM_FIELD)
#undef ROVER_PARAM_FIELD
};

// Index of a parameter by name; kParamCount when unknown.
std::size_t param_index(std::string_view name);

// A complete, validated parameter set. Plain value type: copy freely.
class Params {
public:
    Params();  // built-in defaults

    double get(P p) const { return v_[static_cast<std::size_t>(p)]; }
    double get(std::size_t i) const { return v_[i]; }
    const std::array<double, kParamCount> &values() const { return v_; }

    // Set one value and validate the whole set; on failure throws
    // rover::Error(invalid argument) and leaves *this unchanged.
    void set(std::size_t index, double value);

    // Validate a candidate array of values; throws rover::Error naming the
    // offending parameter. Used by set() and by the loaders.
    static void validate(const std::array<double, kParamCount> &v);
    static Params from_values(const std::array<double, kParamCount> &v);

    std::uint64_t fingerprint() const;

    // The values as named fields (integers converted to int: validation
    // guarantees they are integers within int's range).
    ParamFields fields() const;

    bool operator==(const Params &o) const { return v_ == o.v_; }

private:
    std::array<double, kParamCount> v_;
};

// Loading and dumping (params_json.cpp). Both validate fully before
// returning; the dump uses 17 significant digits so it round-trips.
Params params_from_json(std::string_view text, const std::string &origin);
Params params_from_file(const std::string &path);
std::string params_to_json(const Params &p);

}  // namespace rover
