// The immutable model the simulator runs: parameters plus the quantities
// derived from them once, so that the step loop does no recomputation.
#pragma once

#include <memory>

#include "model/params.hpp"

namespace rover {

struct Model {
    explicit Model(const Params &p);

    Params params;

    double day_length;
    double window_low;   // time remaining at which the solar window ends (L/3)
    double window_high;  // time remaining at which it starts (2L/3)
    double battery_capacity;
    double battery_initial;
    int storage_capacity;

    double picture_time_min, picture_time_span, picture_energy, picture_storage_probability;
    double spectrometer_time_min, spectrometer_time_span, spectrometer_energy;
    double spectrometer_success[3];
    double wait_time, wait_recharge_rate;
    double traverse_time_min, traverse_time_span, traverse_energy_rate, traverse_energy_max;
    double reward[3][2];  // f(pictures, spectrometer)
    int start_importance, start_difficulty;
    int max_spectrometer_runs;  // 0: unlimited
};

using ModelPtr = std::shared_ptr<const Model>;

inline ModelPtr make_model(const Params &p) { return std::make_shared<const Model>(p); }

}  // namespace rover
