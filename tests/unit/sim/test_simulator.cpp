// The simulator's update rules (src/sim/simulator.hpp), each checked at a
// state set by hand against docs/model.md: the solar window fills the
// battery, an unaffordable action or a picture with no free storage is a
// wait, the morning and afternoon parts spend the action's energy, and the
// day's end pays the site the rover is at.
#include <cmath>

#include "sim/simulator.hpp"
#include "../unit.hpp"

using namespace rover;

namespace {

ModelPtr default_model() { return make_model(Params()); }

// A simulator after reset, with its state replaced by the given one.
Simulator at(const ModelPtr &m, const State &s) {
    Simulator sim(m, 1);
    sim.reset(1, 0);
    Snapshot x = sim.snapshot();
    x.state = s;
    sim.restore(x);
    return sim;
}

State site(double time, double battery, int storage) {
    State s{};
    s.time = time;
    s.battery = battery;
    s.storage = storage;
    s.difficulty = s.site_difficulty = 1;
    s.importance = 7;
    s.at_site = true;
    return s;
}

}  // namespace

static void window_fills_the_battery(void **) {
    auto m = default_model();
    const double mid = (m->window_low + m->window_high) / 2;
    Simulator sim = at(m, site(mid, 0.5, 3));
    sim.step(Action::wait);
    assert_true(sim.state().battery == m->battery_capacity);
    assert_true(sim.state().time == mid - m->wait_time);
}

static void unaffordable_action_is_a_wait(void **) {
    auto m = default_model();
    const double morning = m->day_length - 0.5;  // before the window
    const double low = m->spectrometer_energy / 2;
    Simulator sim = at(m, site(morning, low, 3));
    sim.step(Action::spectrometer);
    assert_true(sim.state().time == morning - m->wait_time);
    assert_false(sim.state().spectrometer);
    assert_true(std::fabs(sim.state().battery - (low + m->wait_recharge_rate * m->wait_time)) < 1e-12);
}

static void picture_without_storage_is_a_wait(void **) {
    auto m = default_model();
    const double morning = m->day_length - 0.5;
    Simulator sim = at(m, site(morning, 5.0, 0));
    sim.step(Action::picture);
    assert_int_equal(sim.state().pictures, 0);
    assert_int_equal(sim.state().storage, 0);
    assert_true(sim.state().time == morning - m->wait_time);
}

static void morning_picture_spends_its_energy(void **) {
    auto m = default_model();
    const double morning = m->day_length - 0.5;
    Simulator sim = at(m, site(morning, 5.0, 3));
    sim.step(Action::picture);
    const double tau = morning - sim.state().time;
    assert_true(tau >= m->picture_time_min && tau <= m->picture_time_max);
    assert_true(std::fabs(sim.state().battery - (5.0 - m->picture_energy)) < 1e-12);
    assert_int_equal(sim.state().pictures, 1);
}

static void afternoon_part_spends_after_the_window(void **) {
    // A wait that starts inside the window and ends after its exit: the
    // battery is full at the exit, then recharges for the part after it.
    auto m = default_model();
    const double t0 = m->window_low + m->wait_time / 4;
    Simulator sim = at(m, site(t0, 1.0, 3));
    sim.step(Action::wait);
    const double after = m->window_low - (t0 - m->wait_time);
    const double want = std::min(m->battery_capacity, m->battery_capacity + m->wait_recharge_rate * after);
    assert_true(std::fabs(sim.state().battery - want) < 1e-12);
}

static void day_end_pays_the_site(void **) {
    auto m = default_model();
    State s = site(m->wait_time / 2, 5.0, 3);
    s.pictures = 1;
    s.spectrometer = true;
    Simulator sim = at(m, s);
    const double r = sim.step(Action::wait);
    assert_true(sim.done());
    assert_true(r == 7 * m->reward[1][1]);
    assert_false(sim.state().at_site);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(window_fills_the_battery),
        cmocka_unit_test(unaffordable_action_is_a_wait),
        cmocka_unit_test(picture_without_storage_is_a_wait),
        cmocka_unit_test(morning_picture_spends_its_energy),
        cmocka_unit_test(afternoon_part_spends_after_the_window),
        cmocka_unit_test(day_end_pays_the_site),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
