#include "sim/model.hpp"

namespace rover {

Model::Model(const Params &p) : params(p) {
    auto g = [&p](P k) { return p.get(k); };
    day_length = g(P::day_length);
    window_low = day_length / 3.0;
    window_high = 2.0 * day_length / 3.0;
    battery_capacity = g(P::battery_capacity);
    battery_initial = g(P::battery_initial);
    storage_capacity = static_cast<int>(g(P::storage_capacity));
    picture_time_min = g(P::picture_time_min);
    picture_time_span = g(P::picture_time_max) - picture_time_min;
    picture_energy = g(P::picture_energy);
    picture_storage_probability = g(P::picture_storage_probability);
    spectrometer_time_min = g(P::spectrometer_time_min);
    spectrometer_time_span = g(P::spectrometer_time_max) - spectrometer_time_min;
    spectrometer_energy = g(P::spectrometer_energy);
    spectrometer_success[0] = g(P::spectrometer_success_easy);
    spectrometer_success[1] = g(P::spectrometer_success_medium);
    spectrometer_success[2] = g(P::spectrometer_success_hard);
    wait_time = g(P::wait_time);
    wait_recharge_rate = g(P::wait_recharge_rate);
    traverse_time_min = g(P::traverse_time_min);
    traverse_time_span = g(P::traverse_time_max) - traverse_time_min;
    traverse_energy_rate = g(P::traverse_energy_rate);
    traverse_energy_max = traverse_energy_rate * g(P::traverse_time_max);
    reward[0][0] = g(P::reward_pictures0_spectrometer0);
    reward[1][0] = g(P::reward_pictures1_spectrometer0);
    reward[2][0] = g(P::reward_pictures2_spectrometer0);
    reward[0][1] = g(P::reward_pictures0_spectrometer1);
    reward[1][1] = g(P::reward_pictures1_spectrometer1);
    reward[2][1] = g(P::reward_pictures2_spectrometer1);
    start_importance = static_cast<int>(g(P::start_importance));
    start_difficulty = static_cast<int>(g(P::start_difficulty));
    max_spectrometer_runs = static_cast<int>(g(P::investigate_max_spectrometer_runs));
}

}  // namespace rover
