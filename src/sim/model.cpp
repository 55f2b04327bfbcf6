#include "sim/model.hpp"

namespace rover {

Model::Model(const Params &p) : ParamFields(p.fields()), params(p) {
    window_low = day_length / 3.0;
    window_high = 2.0 * day_length / 3.0;
    picture_time_span = picture_time_max - picture_time_min;
    spectrometer_time_span = spectrometer_time_max - spectrometer_time_min;
    spectrometer_success[0] = spectrometer_success_easy;
    spectrometer_success[1] = spectrometer_success_medium;
    spectrometer_success[2] = spectrometer_success_hard;
    traverse_time_span = traverse_time_max - traverse_time_min;
    traverse_energy_max = traverse_energy_rate * traverse_time_max;
    reward[0][0] = reward_pictures0_spectrometer0;
    reward[1][0] = reward_pictures1_spectrometer0;
    reward[2][0] = reward_pictures2_spectrometer0;
    reward[0][1] = reward_pictures0_spectrometer1;
    reward[1][1] = reward_pictures1_spectrometer1;
    reward[2][1] = reward_pictures2_spectrometer1;
    max_spectrometer_runs = investigate_max_spectrometer_runs;
    base_leave = candidate_sites == 1 && candidate_importance_correlation == 0.0 && hidden_difficulty == 0;
}

}  // namespace rover
