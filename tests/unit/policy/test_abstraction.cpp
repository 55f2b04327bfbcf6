// The state abstraction (src/policy/abstraction.hpp) against docs/model.md's
// "Restricted policy space": time bins by time elapsed, the paper's 60
// states, the index's layout when more bins are used, and bad counts refused.
#include "policy/abstraction.hpp"
#include "util/error.hpp"
#include "../unit.hpp"

using namespace rover;

static State state(double time, double battery, int storage, int difficulty, int importance) {
    State s{};
    s.time = time;
    s.battery = battery;
    s.storage = storage;
    s.difficulty = difficulty;
    s.importance = importance;
    s.at_site = true;
    return s;
}

static void paper_abstraction_has_sixty_states(void **) {
    Model m{Params()};
    Abstraction a(m, 6, 1, 1, 1);
    assert_int_equal(a.states, 60);
    assert_int_equal(a.per_time_bin(), 10);
    // The day's start is bin 0, its end the last bin; importance is the last digit.
    assert_int_equal(a.index(state(m.day_length, 5, 3, 2, 4)), 4);
    assert_int_equal(a.index(state(0.0, 5, 3, 2, 9)), 59);
    // Bin edges: elapsed time L/6 starts bin 1.
    assert_int_equal(a.time_bin(m.day_length - m.day_length / 6), 1);
    assert_int_equal(a.time_bin(m.day_length - m.day_length / 6 + 1e-9), 0);
}

static void index_layout_with_every_bin(void **) {
    Model m{Params()};
    Abstraction a(m, 4, 2, 3, 3);
    assert_int_equal(a.states, 4u * 2 * 3 * 3 * 10);
    // time, battery, storage, difficulty, importance, in that order.
    const State s = state(m.day_length, m.battery_capacity, m.storage_capacity, 2, 5);
    const std::size_t want = ((((0 * 2 + 1) * 3 + 2) * 3) + 2) * 10 + 5;
    assert_int_equal(a.index(s), want);
    assert_true(a.fits(m));
}

static void bad_counts_are_refused(void **) {
    Model m{Params()};
    bool threw = false;
    try {
        Abstraction a(m, 0, 1, 1, 1);
    } catch (const Error &) {
        threw = true;
    }
    assert_true(threw);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_abstraction_has_sixty_states),
        cmocka_unit_test(index_layout_with_every_bin),
        cmocka_unit_test(bad_counts_are_refused),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
