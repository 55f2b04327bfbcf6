// The solver's grid (src/solver/grid.hpp) against the simulator it bounds:
// for states drawn inside a cell, the simulator's own step lands in the
// block of successor cells of the piece its duration fell in (steps 2 and
// 3 of docs/solver.md's argument); the ring of kept slices covers every
// piece, also for durations that are not a whole number of steps in
// floating point; the exact comparison of cell edges.
#include <cmath>
#include <cstdio>
#include <random>

#include "sim/simulator.hpp"
#include "solver/grid.hpp"
#include "../unit.hpp"

using namespace rover;
using namespace rover::grid;

namespace {

ModelPtr model_with(const char *name, double value) {
    Params p;
    if (name != nullptr) p.set(param_index(name), value);
    return make_model(p);
}

Simulator at(const ModelPtr &m, std::uint64_t seed, double time, double battery) {
    Simulator sim(m, seed);
    sim.reset(seed, 0);
    Snapshot x = sim.snapshot();
    State s{};
    s.time = time;
    s.battery = battery;
    s.storage = m->storage_capacity;
    s.difficulty = s.site_difficulty = 1;
    s.importance = 5;
    s.at_site = true;
    x.state = s;
    sim.restore(x);
    return sim;
}

// Whether the successor (T', B') of duration tau from time T lies in the
// block of a piece containing tau (or, when the day ended, of a piece that
// may end it). Membership is tested with a tolerance of 1e-12 h or Ah on
// each side: the block is argued in real numbers, the simulator rounds.
bool in_block(const Geometry &g, const Kernel &K, double T, double tau, double T2, double B2) {
    constexpr double tol = 1e-12;
    for (const Entry &e : K.entries) {
        if (T2 <= 0.0) {
            if (e.end && e.t1 >= T - tol) return true;
            continue;
        }
        if (tau < e.t0 - tol || tau > e.t1 + tol) continue;
        for (int m = e.m_lo; m <= e.m_hi; ++m) {
            if (!(T2 > g.lo(m) - tol && T2 <= g.hi(m) + tol)) continue;
            for (int j = e.j_lo(m); j <= e.j_hi(m); ++j) {
                if (B2 >= g.blo(j) - tol && B2 <= g.bhi(j) + tol) return true;
            }
        }
    }
    return false;
}

// Draws states in cells around the window's edges and the day's end and
// checks each affordable action's successor against its block.
void check_blocks(const ModelPtr &m, double h, double a, int draws) {
    const Geometry g = make_geometry(*m, h, a);
    const auto specs = action_specs(*m);
    const int R = ring_slots(*m, g);
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Action actions[] = {Action::leave, Action::picture, Action::spectrometer, Action::wait};
    const double centres[] = {m->window_low, m->window_high, 0.3, m->day_length - 0.2};
    for (int n = 0; n < draws; ++n) {
        const double c = centres[n % 4];
        const double T = std::clamp(c + (u(rng) - 0.5) * 1.2, 1e-3, m->day_length);
        const int k = std::clamp(static_cast<int>(std::ceil(T / h)) - 1, 0, g.nT - 1);
        const int j = static_cast<int>(u(rng) * g.nB) % g.nB;
        const double t = g.lo(k) + (0.001 + 0.998 * u(rng)) * (g.hi(k) - g.lo(k));
        const double b = g.blo(j) + 0.999 * u(rng) * (g.bhi(j) - g.blo(j));
        for (int ai = 0; ai < 4; ++ai) {
            const ActionSpec &act = specs[static_cast<std::size_t>(ai)];
            const bool window = t >= m->window_low && t <= m->window_high;
            if (act.afford >= 0.0 && !window && b < act.afford) continue;  // a wait, the wait's kernel
            const Kernel K = build_kernel(g, k, j, act, R);
            Simulator sim = at(m, 1000 + static_cast<std::uint64_t>(n), t, b);
            sim.step(actions[ai]);
            const double T2 = sim.state().time, B2 = sim.state().battery;
            const double tau = t - T2;
            if (!in_block(g, K, t, tau, T2, B2)) {
                std::fprintf(stderr, "h %g a %g: action %d from (T %.17g, B %.17g) in cell (%d, %d): (T' %.17g, B' %.17g) outside the block\n",
                             h, a, ai, t, b, k, j, T2, B2);
                fail();
            }
        }
    }
}

}  // namespace

// The default grid, a non-dyadic one and a coarse one with a long drive.
static void successors_lie_in_their_blocks(void **) {
    check_blocks(model_with(nullptr, 0), 1.0 / 32.0, 0.1, 4000);
    check_blocks(model_with(nullptr, 0), 0.1, 0.4, 4000);
    check_blocks(model_with(nullptr, 0), 0.07, 0.3, 4000);
    check_blocks(model_with("traverse_time_max", 0.6), 0.05, 0.25, 4000);
    check_blocks(model_with("wait_time", 0.3), 0.1, 0.5, 4000);
}

// A drive in progress at the window's exit: a successor cell m past the
// exit is reached with at most L/3 - m h of the drive after it, so its
// batteries start at capacity - rate x (L/3 - m h), not at capacity minus
// the whole drive's energy (2.65 Ah by default) as a rule blind to m gives.
static void window_exit_rows_are_narrow(void **) {
    auto m = model_with(nullptr, 0);
    const Geometry g = make_geometry(*m, 1.0 / 32.0, 0.1);
    const auto specs = action_specs(*m);
    const ActionSpec &drive = specs[0];
    const int R = ring_slots(*m, g);
    // Drives from this cell end on both sides of the exit.
    const int k = static_cast<int>(std::ceil((m->window_low + drive.tmin) / g.h));
    const Kernel K = build_kernel(g, k, g.nB - 1, drive, R);
    const int whole = static_cast<int>(std::floor((g.cap - drive.rate * drive.tmax) / g.a));
    bool narrow = false;
    for (const Entry &e : K.entries) {
        for (int mc = e.m_lo; mc <= e.m_hi; ++mc) {
            const double after = std::clamp(m->window_low - g.lo(mc), 0.0, drive.tmax);
            const int least = static_cast<int>(std::floor((g.cap - drive.rate * after) / g.a)) - 1;
            if (e.j_lo(mc) < least) {
                std::fprintf(stderr, "cell %d: row %d starts at battery cell %d, below %d\n", k, mc, e.j_lo(mc), least);
                fail();
            }
            if (after <= g.h && least > whole + 5) narrow = true;
        }
    }
    assert_true(narrow);
}

// Durations that are not whole numbers of steps in floating point (0.3 h
// over 0.1 h is 2.9999999999999996): every piece's successors lie within
// the ring, and the ring is not larger than it needs (floor + 2, or one
// more when the duration is a step multiple by rounding only).
static void ring_covers_every_piece(void **) {
    const double steps[] = {0.1, 0.05, 0.03, 1.0 / 32.0, 0.07};
    const double waits[] = {0.25, 0.3, 0.6, 0.7, 1.2};
    for (double w : waits) {
        auto m = model_with("wait_time", w);
        const auto specs = action_specs(*m);
        for (double h : steps) {
            const Geometry g = make_geometry(*m, h, 1.0);
            const int R = ring_slots(*m, g);
            const double longest = std::max(w, specs[1].tmax);
            assert_true(R <= static_cast<int>(std::floor(longest / h)) + 3);
            for (int k = 0; k < g.nT; ++k) {
                for (const ActionSpec &act : specs) {
                    // Throws ROVER_E_INTERNAL if a successor lay beyond the ring.
                    const Kernel K = build_kernel(g, k, 0, act, R);
                    for (const Entry &e : K.entries) assert_true(e.m_hi < k);
                }
            }
        }
    }
}

// The edges are compared in real numbers, not after the difference rounds.
static void edges_compare_exactly(void **) {
    assert_true(at_least(2.0, 1.0, 1.0) && at_most(2.0, 1.0, 1.0));
    // 1 - 2^-60 rounds to 1 in a difference with 2^-60, but is below it.
    const double tiny = std::ldexp(1.0, -60);
    assert_true(1.0 - tiny == 1.0);
    assert_false(at_least(1.0, tiny, 1.0));
    assert_true(at_most(1.0, tiny, 1.0));
    assert_true(at_least(1.0, -tiny, 1.0));
    assert_false(at_most(1.0, -tiny, 1.0));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(successors_lie_in_their_blocks),
        cmocka_unit_test(window_exit_rows_are_narrow),
        cmocka_unit_test(ring_covers_every_piece),
        cmocka_unit_test(edges_compare_exactly),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
