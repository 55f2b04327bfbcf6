// The solver's grid (docs/solver.md, "The model of the solver" and steps
// 1-3 of the bound's argument): the (time, battery) cells, the pieces of an
// action's duration, and for a cell and an action the block of successor
// cells that every duration of a piece reaches.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "sim/model.hpp"

namespace rover::grid {

// Widening, in cells, of every cell index computed from a non-lattice real
// number, so that rounding can only add a neighbouring cell, never drop one.
inline constexpr double kWiden = 1e-9;

// One primitive action as the battery and the clock see it.
struct ActionSpec {
    double tmin, tmax;   // duration, uniform on [tmin, tmax] (a point when equal)
    double energy;       // fixed energy of the action (picture, spectrometer)
    double rate;         // energy per hour of the action (leave)
    double recharge;     // recharge rate outside the window (wait)
    double afford;       // the battery it needs outside the window; < 0: always affordable
};

// A piece of the duration's range, with the block of successor cells that
// the (time, battery) cell reaches for every duration in the piece: the
// time cells m_lo .. m_hi and, per time cell, its own battery cells (the
// battery after an action that ends past the window's exit depends on how
// far past it the action ends, so on the successor's time cell).
struct Entry {
    // A piece of length at most h reaches at most 4 time cells, the
    // widening of a non-lattice cell index included.
    static constexpr int kRows = 4;
    double p;            // probability of the piece
    double t0, t1;       // the piece of the duration, [t0, t1]
    int m_lo, m_hi;      // successor time cells (m_hi < 0: the day ends for every state)
    std::array<int, kRows> jl, jh;  // successor battery cells of time cell m_lo + r
    bool end;            // the day may end (tau >= T) for some state of the cell
    int j_lo(int m) const { return jl[static_cast<std::size_t>(m - m_lo)]; }
    int j_hi(int m) const { return jh[static_cast<std::size_t>(m - m_lo)]; }
};

struct Kernel {
    std::vector<Entry> entries;
    bool affordable = true, unaffordable = false;
    bool self = false;  // an entry reaches the cell's own time slice
};

struct Geometry {
    double h, a, L, cap, wl, wh;
    int nT, nB;
    double eps;  // tolerance of the window and threshold tests, in hours or Ah

    double lo(int k) const { return k * h; }
    double hi(int k) const { return k + 1 == nT ? L : (k + 1) * h; }
    double blo(int j) const { return j * a; }
    double bhi(int j) const { return j + 1 == nB ? cap : (j + 1) * a; }
};

// The four primitive actions of the model, in rover::Action order.
std::array<ActionSpec, 4> action_specs(const Model &m);

// The cells of a grid of the given steps (validated by the caller).
Geometry make_geometry(const Model &m, double time_step, double battery_step);

// The regimes and pieces of action act from cell (k, j), with the block of
// each piece. ring_span: the slices kept (ring_slots); a piece reaching
// further is an internal error.
Kernel build_kernel(const Geometry &g, int k, int j, const ActionSpec &act, int ring_span);

// How many slices a successor can reach back, plus one: the ring's size.
int ring_slots(const Model &m, const Geometry &g);

// Whether x - y >= c (at_least) or x - y <= c (at_most) in real numbers.
bool at_least(double x, double y, double c);
bool at_most(double x, double y, double c);

}  // namespace rover::grid
