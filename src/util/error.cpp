#include "util/error.hpp"

#include <charconv>

namespace rover {

std::string format_double(double v) {
    // Shortest text that reads back exactly, without a needless exponent
    // ("10", not "1e+01"): people read these in error messages.
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

}  // namespace rover
