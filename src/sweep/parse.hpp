// Helpers of the sweep file's parsers (spec.cpp, kinds.cpp): JSON pointers
// for the positions of problems, and typed reads that name them.
#pragma once

#include <cmath>
#include <string>

#include "sweep.hpp"

namespace rover_sweep::parse {

// One JSON pointer step (RFC 6901 escapes).
inline std::string step(const std::string &pointer, const std::string &key) {
    std::string k;
    for (char c : key) {
        if (c == '~') k += "~0";
        else if (c == '/') k += "~1";
        else k += c;
    }
    return pointer + "/" + k;
}

inline std::string step(const std::string &pointer, std::size_t i) { return pointer + "/" + std::to_string(i); }

[[noreturn]] inline void fail(const std::string &source, const std::string &pointer, const std::string &what) {
    throw SpecError(source + ": at " + (pointer.empty() ? std::string("/") : pointer) + ": " + what);
}

// The current spec's file name, for the messages of the policy parsers
// (which the registry calls with the value and its pointer only).
inline thread_local const std::string *g_source = nullptr;

[[noreturn]] inline void fail_here(const std::string &pointer, const std::string &what) {
    fail(g_source ? *g_source : std::string("sweep file"), pointer, what);
}

inline std::string type_name(const json &v) { return v.type_name(); }

inline std::uint64_t get_uint(const json &v, const std::string &pointer, std::uint64_t lo, std::uint64_t hi,
                       const char *what) {
    std::uint64_t x = 0;
    if (v.is_number_unsigned()) {
        x = v.get<std::uint64_t>();
    } else if (v.is_number_integer()) {
        fail_here(pointer, std::string("expected ") + what + ", a whole number >= " + std::to_string(lo) + ", got " +
                               v.dump());
    } else if (v.is_number_float()) {
        double d = v.get<double>();
        // 1e6 is written as a float in JSON; accept it when it is whole.
        if (!(d >= 0 && d <= 1.8e19 && std::floor(d) == d)) {
            fail_here(pointer, std::string("expected ") + what + ", a whole number, got " + v.dump());
        }
        x = static_cast<std::uint64_t>(d);
    } else {
        fail_here(pointer, std::string("expected ") + what + " (a whole number), got " + type_name(v));
    }
    if (x < lo || x > hi) {
        fail_here(pointer, std::string(what) + " " + std::to_string(x) + " is out of range [" + std::to_string(lo) +
                               ", " + std::to_string(hi) + "]");
    }
    return x;
}

inline double get_real(const json &v, const std::string &pointer, const char *what) {
    if (!v.is_number()) fail_here(pointer, std::string("expected ") + what + " (a number), got " + type_name(v));
    double d = v.get<double>();
    if (!std::isfinite(d)) fail_here(pointer, std::string("expected a finite ") + what);
    return d;
}

// A string member (non-empty).
inline std::string get_string(const json &v, const std::string &pointer, const char *what) {
    if (!v.is_string() || v.get<std::string>().empty()) {
        fail_here(pointer, std::string("expected ") + what + " (a non-empty string), got " + (v.is_string() ? "\"\"" : type_name(v)));
    }
    return v.get<std::string>();
}

// A relative file name is read from the sweep file's folder.
std::string resolve(const std::string &base_dir, const std::string &path);

}  // namespace rover_sweep::parse
