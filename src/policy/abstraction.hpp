// The state abstraction: time, battery, storage and difficulty bins, and the
// importance value. docs/model.md ("Restricted policy space") defines it.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "sim/model.hpp"
#include "sim/simulator.hpp"

namespace rover {

struct Abstraction {
    // Validates and throws rover::Error on a bad count.
    Abstraction(const Model &m, std::uint32_t time_bins, std::uint32_t battery_bins, std::uint32_t storage_bins,
                std::uint32_t difficulty_bins);

    std::uint32_t time_bins, battery_bins, storage_bins, difficulty_bins;
    // The ranges the bins split; a model with other ranges does not fit.
    double day_length, battery_capacity;
    int storage_capacity;
    std::size_t states;

    bool fits(const Model &m) const {
        return m.day_length == day_length && m.battery_capacity == battery_capacity &&
               m.storage_capacity == storage_capacity;
    }

    std::uint32_t time_bin(double time_remaining) const {
        double elapsed = day_length - time_remaining;
        auto b = static_cast<std::uint32_t>(std::max(0.0, elapsed) * time_bins / day_length);
        return std::min(b, time_bins - 1);
    }

    std::size_t index(const State &s) const {
        std::size_t i = time_bin(s.time);
        if (battery_bins > 1) {
            auto b = static_cast<std::uint32_t>(s.battery * battery_bins / battery_capacity);
            i = i * battery_bins + std::min(b, battery_bins - 1);
        }
        if (storage_bins > 1) {
            auto b = static_cast<std::uint32_t>(static_cast<std::uint64_t>(s.storage) * storage_bins /
                                                static_cast<std::uint64_t>(storage_capacity + 1));
            i = i * storage_bins + std::min(b, storage_bins - 1);
        }
        if (difficulty_bins > 1) i = i * difficulty_bins + static_cast<std::size_t>(s.difficulty);
        return i * 10 + static_cast<std::size_t>(s.importance);
    }

    // States per time bin: the stride of the time bin in the index.
    std::size_t per_time_bin() const { return states / time_bins; }

    bool operator==(const Abstraction &o) const {
        return time_bins == o.time_bins && battery_bins == o.battery_bins && storage_bins == o.storage_bins &&
               difficulty_bins == o.difficulty_bins && day_length == o.day_length &&
               battery_capacity == o.battery_capacity && storage_capacity == o.storage_capacity;
    }
};

}  // namespace rover
