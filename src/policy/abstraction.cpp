#include "policy/abstraction.hpp"

#include <string>

#include "util/error.hpp"
#include "rover-mdp/policy.h"

namespace rover {

namespace {
void check_bins(const char *what, std::uint32_t n, std::uint32_t max) {
    if (n < 1 || n > max) {
        fail(ROVER_E_INVALID_ARGUMENT, std::string(what) + " = " + std::to_string(n) + " is outside [1, " +
                                           std::to_string(max) + "]");
    }
}
}  // namespace

Abstraction::Abstraction(const Model &m, std::uint32_t tb, std::uint32_t bb, std::uint32_t sb, std::uint32_t db)
    : time_bins(tb),
      battery_bins(bb),
      storage_bins(sb),
      difficulty_bins(db),
      day_length(m.day_length),
      battery_capacity(m.battery_capacity),
      storage_capacity(m.storage_capacity),
      states(0) {
    check_bins("time_bins", tb, ROVER_MAX_BINS);
    check_bins("battery_bins", bb, ROVER_MAX_BINS);
    check_bins("storage_bins", sb, static_cast<std::uint32_t>(m.storage_capacity) + 1);
    if (db != 1 && db != 3) {
        fail(ROVER_E_INVALID_ARGUMENT, "difficulty_bins = " + std::to_string(db) + " must be 1 or 3");
    }
    std::uint64_t n = static_cast<std::uint64_t>(tb) * bb * sb * db * 10;
    if (n > ROVER_MAX_ABSTRACT_STATES) {
        fail(ROVER_E_LIMIT, "the abstraction would have " + std::to_string(n) + " states, over the limit of " +
                                std::to_string(ROVER_MAX_ABSTRACT_STATES));
    }
    states = static_cast<std::size_t>(n);
}

}  // namespace rover
