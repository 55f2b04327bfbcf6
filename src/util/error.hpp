// The exception type the core throws; the C API turns it into a status code.
#pragma once

#include <stdexcept>
#include <string>

#include "rover-mdp/common.h"

namespace rover {

class Error : public std::runtime_error {
public:
    Error(rover_status status, const std::string &message)
        : std::runtime_error(message), status_(status) {}
    rover_status status() const { return status_; }

private:
    rover_status status_;
};

[[noreturn]] inline void fail(rover_status status, const std::string &message) {
    throw Error(status, message);
}

// Shortest text that reads back as the same double.
std::string format_double(double v);

}  // namespace rover
