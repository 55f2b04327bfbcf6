#include "model/params.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <type_traits>

#include "util/error.hpp"

namespace rover {

namespace {

// Defaults are the calibrated values documented in docs/model.md; the
// calibration that produced them is `rover-mdp calibrate`.
const std::array<ParamInfo, kParamCount> kTable = {{
#define ROVER_PARAM_INFO(field, unit, min, max, kind, def, doc) \
    {#field, unit, min, max, std::is_same_v<Param##kind, int>, def, doc},
    ROVER_PARAMS(ROVER_PARAM_INFO)
#undef ROVER_PARAM_INFO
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
                                               format_double(info.max) + "]" +
                                               (std::string(info.unit) == "1" ? std::string()
                                                                              : std::string(" (unit: ") + info.unit + ")"));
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

ParamFields Params::fields() const {
    ParamFields f;
#define ROVER_PARAM_GET(field, unit, min, max, kind, def, doc) f.field = static_cast<Param##kind>(get(P::field));
    ROVER_PARAMS(ROVER_PARAM_GET)
#undef ROVER_PARAM_GET
    return f;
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
        if (i >= kFingerprintCore && v_[i] == kTable[i].default_value) continue;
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
