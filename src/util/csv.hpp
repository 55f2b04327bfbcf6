// One CSV field as RFC 4180 writes it: quoted, with inner quotes doubled,
// when it holds a comma, a quote or a newline; as given otherwise.
//
// Header-only and dependency-free on purpose: the rover-mdp command's output
// layer and the sweep runner (both clients of the public C API only) write
// their CSV files with this one definition.
#pragma once

#include <string>

namespace rover::util {

inline std::string csv_field(const std::string &s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) {
        if (c == '"') q += '"';
        q += c;
    }
    return q + "\"";
}

}  // namespace rover::util
