#include "model/params.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "model/error.hpp"

namespace rover {

namespace {

// Defaults are the calibrated values documented in docs/model.md; the
// calibration that produced them is `rover-mdp calibrate`.
const std::array<ParamInfo, kParamCount> kTable = {{
    {"day_length", "h", 1.0, 1000.0, false, 12.0, "length of the day between two communications"},
    {"battery_capacity", "Ah", 0.1, 1000.0, false, 10.0, "battery capacity; the charge during the solar window"},
    {"battery_initial", "Ah", 0.0, 1000.0, false, 9.56, "battery charge at the start of the day"},
    {"storage_capacity", "M", 0.0, 64.0, true, 4.0, "free data storage at the start of the day, in units of 1 M"},
    {"picture_time_min", "h", 1e-3, 24.0, false, 0.153, "shortest duration of a picture"},
    {"picture_time_max", "h", 1e-3, 24.0, false, 0.242, "longest duration of a picture"},
    {"picture_energy", "Ah", 0.0, 1000.0, false, 0.0474, "battery used by a picture"},
    {"picture_storage_probability", "1", 0.0, 1.0, false, 0.394, "probability that a picture fills one unit of storage"},
    {"spectrometer_time_min", "h", 1e-3, 24.0, false, 0.107, "shortest duration of a spectrometer run"},
    {"spectrometer_time_max", "h", 1e-3, 24.0, false, 0.227, "longest duration of a spectrometer run"},
    {"spectrometer_energy", "Ah", 0.0, 1000.0, false, 0.247, "battery used by a spectrometer run"},
    {"spectrometer_success_easy", "1", 0.0, 1.0, false, 0.918, "probability that a run gives satisfactory data at an easy site"},
    {"spectrometer_success_medium", "1", 0.0, 1.0, false, 0.676, "probability that a run gives satisfactory data at a medium site"},
    {"spectrometer_success_hard", "1", 0.0, 1.0, false, 0.32, "probability that a run gives satisfactory data at a hard site"},
    {"wait_time", "h", 1e-3, 24.0, false, 0.25, "duration of one wait"},
    {"wait_recharge_rate", "Ah/h", 0.0, 1000.0, false, 0.0931, "charging rate while waiting outside the solar window"},
    {"traverse_time_min", "h", 1e-3, 24.0, false, 0.152, "shortest traversal to the next site"},
    {"traverse_time_max", "h", 1e-3, 24.0, false, 0.179, "longest traversal to the next site"},
    {"traverse_energy_rate", "Ah/h", 0.0, 1000.0, false, 14.8, "battery used per hour of driving"},
    {"reward_pictures0_spectrometer0", "1", 0.0, 1000.0, false, 0.0, "f(0 pictures, no spectrometer data)"},
    {"reward_pictures1_spectrometer0", "1", 0.0, 1000.0, false, 0.541, "f(1 picture, no spectrometer data)"},
    {"reward_pictures2_spectrometer0", "1", 0.0, 1000.0, false, 1.082, "f(2 pictures, no spectrometer data)"},
    {"reward_pictures0_spectrometer1", "1", 0.0, 1000.0, false, 1.93, "f(0 pictures, spectrometer data)"},
    {"reward_pictures1_spectrometer1", "1", 0.0, 1000.0, false, 2.471, "f(1 picture, spectrometer data)"},
    {"reward_pictures2_spectrometer1", "1", 0.0, 1000.0, false, 3.012, "f(2 pictures, spectrometer data)"},
    {"start_importance", "1", 0.0, 9.0, true, 0.0, "importance of the site where the day starts"},
    {"start_difficulty", "1", 0.0, 2.0, true, 0.0, "difficulty of the site where the day starts (0 easy, 1 medium, 2 hard)"},
    {"investigate_max_spectrometer_runs", "1", 0.0, 1000.0, true, 0.0, "spectrometer runs the investigate macro makes at most (0: no limit)"},
}};

void check_order(const std::array<double, kParamCount> &v, P lo, P hi) {
    const auto &t = kTable;
    double a = v[static_cast<std::size_t>(lo)];
    double b = v[static_cast<std::size_t>(hi)];
    if (a > b) {
        fail(ROVER_E_INVALID_ARGUMENT,
             std::string("parameter ") + t[static_cast<std::size_t>(lo)].name + " = " + format_double(a) +
                 " must not exceed " + t[static_cast<std::size_t>(hi)].name + " = " + format_double(b));
    }
}

void check_le(const std::array<double, kParamCount> &v, P small, P big, const char *why) {
    double a = v[static_cast<std::size_t>(small)];
    double b = v[static_cast<std::size_t>(big)];
    if (a > b) {
        fail(ROVER_E_INVALID_ARGUMENT,
             std::string("parameter ") + kTable[static_cast<std::size_t>(small)].name + " = " + format_double(a) +
                 " must not exceed " + kTable[static_cast<std::size_t>(big)].name + " = " + format_double(b) + " (" +
                 why + ")");
    }
}

}  // namespace

const std::array<ParamInfo, kParamCount> &param_table() { return kTable; }

std::size_t param_index(std::string_view name) {
    for (std::size_t i = 0; i < kParamCount; ++i) {
        if (name == kTable[i].name) return i;
    }
    return kParamCount;
}

std::string format_double(double v) {
    // Shortest text that reads back exactly, without a needless exponent
    // ("10", not "1e+01"): people read these in error messages.
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

Params::Params() {
    for (std::size_t i = 0; i < kParamCount; ++i) v_[i] = kTable[i].default_value;
}

void Params::validate(const std::array<double, kParamCount> &v) {
    for (std::size_t i = 0; i < kParamCount; ++i) {
        const ParamInfo &info = kTable[i];
        double x = v[i];
        if (!std::isfinite(x)) {
            fail(ROVER_E_INVALID_ARGUMENT, std::string("parameter ") + info.name + " = " + format_double(x) +
                                               " is not a finite number");
        }
        if (x < info.min || x > info.max) {
            fail(ROVER_E_INVALID_ARGUMENT, std::string("parameter ") + info.name + " = " + format_double(x) +
                                               " is outside its range [" + format_double(info.min) + ", " +
                                               format_double(info.max) + "] " + info.unit);
        }
        if (info.integer && x != std::floor(x)) {
            fail(ROVER_E_INVALID_ARGUMENT,
                 std::string("parameter ") + info.name + " = " + format_double(x) + " must be an integer");
        }
    }
    check_order(v, P::picture_time_min, P::picture_time_max);
    check_order(v, P::spectrometer_time_min, P::spectrometer_time_max);
    check_order(v, P::traverse_time_min, P::traverse_time_max);
    check_le(v, P::battery_initial, P::battery_capacity, "the battery cannot start above its capacity");
    check_le(v, P::picture_energy, P::battery_capacity, "a picture could never be taken");
    check_le(v, P::spectrometer_energy, P::battery_capacity, "the spectrometer could never run");
    double drive = v[static_cast<std::size_t>(P::traverse_energy_rate)] * v[static_cast<std::size_t>(P::traverse_time_max)];
    if (drive > v[static_cast<std::size_t>(P::battery_capacity)]) {
        fail(ROVER_E_INVALID_ARGUMENT,
             "parameters traverse_energy_rate * traverse_time_max = " + format_double(drive) +
                 " Ah must not exceed battery_capacity = " +
                 format_double(v[static_cast<std::size_t>(P::battery_capacity)]) + " Ah (the rover could never leave a site)");
    }
}

Params Params::from_values(const std::array<double, kParamCount> &v) {
    validate(v);
    Params p;
    p.v_ = v;
    return p;
}

void Params::set(std::size_t index, double value) {
    if (index >= kParamCount) fail(ROVER_E_INVALID_ARGUMENT, "parameter index out of range");
    std::array<double, kParamCount> next = v_;
    next[index] = value;
    validate(next);
    v_ = next;
}

std::uint64_t Params::fingerprint() const {
    // FNV-1a over each name and the little-endian bytes of its IEEE-754 value:
    // independent of host byte order and of the order of keys in a file.
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&h](unsigned char c) {
        h ^= c;
        h *= 1099511628211ull;
    };
    for (std::size_t i = 0; i < kParamCount; ++i) {
        for (const char *s = kTable[i].name; *s; ++s) mix(static_cast<unsigned char>(*s));
        mix(0);
        std::uint64_t bits;
        double x = v_[i] == 0.0 ? 0.0 : v_[i];  // -0 and +0 are the same parameter
        std::memcpy(&bits, &x, sizeof bits);
        for (int b = 0; b < 8; ++b) mix(static_cast<unsigned char>(bits >> (8 * b)));
    }
    return h;
}

}  // namespace rover
