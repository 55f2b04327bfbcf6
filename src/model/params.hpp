// The model's parameter set: names, units, ranges, defaults and validation.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace rover {

// Index of every parameter; the order is the order of the JSON dump and of
// the fingerprint, so append new parameters at the end.
enum class P : std::size_t {
    day_length,
    battery_capacity,
    battery_initial,
    storage_capacity,
    picture_time_min,
    picture_time_max,
    picture_energy,
    picture_storage_probability,
    spectrometer_time_min,
    spectrometer_time_max,
    spectrometer_energy,
    spectrometer_success_easy,
    spectrometer_success_medium,
    spectrometer_success_hard,
    wait_time,
    wait_recharge_rate,
    traverse_time_min,
    traverse_time_max,
    traverse_energy_rate,
    reward_pictures0_spectrometer0,
    reward_pictures1_spectrometer0,
    reward_pictures2_spectrometer0,
    reward_pictures0_spectrometer1,
    reward_pictures1_spectrometer1,
    reward_pictures2_spectrometer1,
    start_importance,
    start_difficulty,
    investigate_max_spectrometer_runs,
    count_
};

inline constexpr std::size_t kParamCount = static_cast<std::size_t>(P::count_);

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

    bool operator==(const Params &o) const { return v_ == o.v_; }

private:
    std::array<double, kParamCount> v_;
};

// Loading and dumping (params_json.cpp). Both validate fully before
// returning; the dump uses 17 significant digits so it round-trips.
Params params_from_json(std::string_view text, const std::string &origin);
Params params_from_file(const std::string &path);
std::string params_to_json(const Params &p);

// Limit on parameter and policy files, protecting memory.
inline constexpr std::size_t kMaxFileBytes = 16u * 1024u * 1024u;

}  // namespace rover
