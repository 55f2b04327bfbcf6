// The immutable model the simulator runs: parameters plus the quantities
// derived from them once, so that the step loop does no recomputation.
#pragma once

#include <memory>

#include "model/params.hpp"

namespace rover {

// Every parameter of the list (model/params_list.hpp) is a field inherited
// from ParamFields, under its own name (m.day_length, m.picture_energy, ...);
// the members below are only what is computed from them.
struct Model : ParamFields {
    explicit Model(const Params &p);

    Params params;

    double window_low;   // time remaining at which the solar window ends (L/3)
    double window_high;  // time remaining at which it starts (2L/3)
    double picture_time_span;
    double spectrometer_time_span;
    double spectrometer_success[3];  // by difficulty
    double traverse_time_span, traverse_energy_max;
    double reward[3][2];  // f(pictures, spectrometer)
    int max_spectrometer_runs;  // 0: unlimited
    // One candidate, no correlation, difficulty observed: the leave of the
    // base model, which the simulator takes by its own short path.
    bool base_leave;
};

using ModelPtr = std::shared_ptr<const Model>;

inline ModelPtr make_model(const Params &p) { return std::make_shared<const Model>(p); }

}  // namespace rover
