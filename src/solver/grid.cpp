#include "solver/grid.hpp"

#include <algorithm>
#include <cmath>

#include "util/error.hpp"

namespace rover::grid {

// The four primitive actions of the model, in rover::Action order.
std::array<ActionSpec, 4> action_specs(const Model &m) {
    return {ActionSpec{m.traverse_time_min, m.traverse_time_min + m.traverse_time_span, 0.0, m.traverse_energy_rate,
                       0.0, m.traverse_energy_max},
            ActionSpec{m.picture_time_min, m.picture_time_min + m.picture_time_span, m.picture_energy, 0.0, 0.0,
                       m.picture_energy},
            ActionSpec{m.spectrometer_time_min, m.spectrometer_time_min + m.spectrometer_time_span,
                       m.spectrometer_energy, 0.0, 0.0, m.spectrometer_energy},
            ActionSpec{m.wait_time, m.wait_time, 0.0, 0.0, m.wait_recharge_rate, -1.0}};
}

namespace {

// n with n h == t in floating point, if there is one.
bool lattice_index(const Geometry &g, double t, long &n) {
    double q = std::floor(t / g.h + 0.5);
    n = static_cast<long>(q);
    return q * g.h == t;
}

// Whether x - y >= c (at_least) or x - y <= c (at_most) in real numbers, for
// doubles x, y, c: the difference is formed exactly as s + e (Knuth's
// two-sum; e is at most half an ulp of s, so s > c already implies
// x - y >= c), and a cell edge computed in floating point is compared
// without rounding.
void exact_difference(double x, double y, double &s, double &e) {
    s = x - y;
    const double yv = s - x, xv = s - yv;
    e = (x - xv) + (-y - yv);
}

}  // namespace

bool at_least(double x, double y, double c) {
    double s, e;
    exact_difference(x, y, s, e);
    return s > c || (s == c && e >= 0.0);
}
bool at_most(double x, double y, double c) {
    double s, e;
    exact_difference(x, y, s, e);
    return s < c || (s == c && e <= 0.0);
}

namespace {

// The lowest successor time cell of a duration ending at t1 from time cell
// k, by the widened real-number path (below the lattice path's k - n when
// t1 = n h). Correctly rounded operations are monotone, so it never rises
// as t1 grows: its value at the longest duration bounds every piece's.
int widened_m_lo(const Geometry &g, int k, double t1) {
    return static_cast<int>(std::floor((g.lo(k) - t1) / g.h - kWiden));
}

// The successor battery cells in time cell m of a piece [t0, t1] from cell
// (k, j): the union of the simulator's three ways (docs/solver.md, step 3),
// with the successor's time T' = T - tau in (am, bm], the part of time cell
// m that the piece reaches from the cell.
void battery_rows(const Geometry &g, int k, int j, const ActionSpec &act, double t0, double t1, int m, int &jl,
                  int &jh) {
    const double lo = g.lo(k), hi = g.hi(k), blo = g.blo(j), bhi = g.bhi(j);
    const double am = std::max(g.lo(m), lo - t1), bm = std::min(g.hi(m), hi - t0);
    // The battery change over a whole duration outside the window.
    double dmin, dmax;
    if (act.rate > 0.0) {
        dmin = -act.rate * t1;
        dmax = -act.rate * t0;
    } else {
        dmin = act.recharge * t0 - act.energy;
        dmax = act.recharge * t1 - act.energy;
    }
    double bl = INFINITY, bh = -INFINITY;
    const bool morning = bm > g.wh - g.eps;                               // T' > 2L/3
    const bool afternoon = lo < g.wl + g.eps && am < g.wl + g.eps;        // T < L/3
    const bool touch = hi >= g.wl - g.eps && am <= g.wh + g.eps && bm + t1 >= g.wl - g.eps;  // T >= L/3, T' <= 2L/3
    if (morning || afternoon) {
        bl = std::min(bl, std::clamp(blo + dmin, 0.0, g.cap));
        bh = std::max(bh, std::clamp(bhi + dmax, 0.0, g.cap));
    }
    if (touch) {
        // Full at the window, then the part after its exit, L/3 - T' (0
        // when T' >= L/3), which lies in [pmin, pmax] and is at most tau.
        const double pmax = std::clamp(g.wl - am + g.eps, 0.0, t1);
        const double pmin = std::clamp(g.wl - bm - g.eps, 0.0, t1);
        // A fixed energy is used at the rate e / tau: part / tau of it.
        const double dlo = act.recharge * pmin - act.rate * pmax - act.energy * std::min(1.0, pmax / t0);
        const double dhi = act.recharge * pmax - act.rate * pmin - act.energy * std::min(1.0, pmin / t1);
        bl = std::min(bl, std::clamp(g.cap + std::min(0.0, dlo), 0.0, g.cap));
        bh = std::max(bh, std::clamp(g.cap + std::min(0.0, dhi), 0.0, g.cap));
    }
    if (!(bl <= bh)) {
        // A cell reached only through the widening of its index: the
        // neighbour's range (every way possible) keeps the block sound.
        bl = std::clamp(blo + std::min(0.0, dmin), 0.0, g.cap);
        bh = g.cap;
    }
    jh = std::min(g.nB - 1, static_cast<int>(std::floor(bh / g.a + kWiden)));
    jl = std::min(jh, std::max(0, static_cast<int>(std::floor(bl / g.a - kWiden))));
}

}  // namespace

Kernel build_kernel(const Geometry &g, int k, int j, const ActionSpec &act, int ring_span) {
    Kernel K;
    const double lo = g.lo(k), hi = g.hi(k), blo = g.blo(j), bhi = g.bhi(j);
    if (act.afford >= 0.0) {
        const bool in_window = hi >= g.wl - g.eps && lo < g.wh + g.eps;
        const bool out_window = lo < g.wl + g.eps || hi > g.wh - g.eps;
        K.affordable = in_window || bhi >= act.afford - g.eps;
        K.unaffordable = out_window && blo < act.afford + g.eps;
    }

    // Pieces of the duration: split at the time lattice (so that each piece
    // reaches at most two time cells) and, for the drive, into parts whose
    // energy spread is at most one battery step.
    std::vector<double> cuts;
    cuts.push_back(act.tmin);
    if (act.tmax > act.tmin) {
        long n0 = static_cast<long>(std::floor(act.tmin / g.h)) + 1;
        for (long n = n0; n * g.h < act.tmax; ++n) {
            if (n * g.h > act.tmin) cuts.push_back(n * g.h);
        }
        cuts.push_back(act.tmax);
        if (act.rate > 0.0) {
            std::vector<double> fine;
            const double width = g.a / act.rate;
            for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
                fine.push_back(cuts[c]);
                const double len = cuts[c + 1] - cuts[c];
                const int parts = static_cast<int>(std::ceil(len / width));
                for (int q = 1; q < parts; ++q) fine.push_back(cuts[c] + len * q / parts);
            }
            fine.push_back(cuts.back());
            cuts.swap(fine);
        }
    } else {
        cuts.push_back(act.tmax);
    }
    const double span = act.tmax - act.tmin;
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
        const double t0 = cuts[c], t1 = cuts[c + 1];
        Entry e{};
        e.p = span > 0.0 ? (t1 - t0) / span : 1.0;
        e.t0 = t0;
        e.t1 = t1;
        long n;
        // T' = T - tau lies in (lo - t1, hi - t0].
        // On the lattice (t1 = n h in floating point) the successors are above
        // the bottom of cell k - n when lo - t1 >= (k - n) h in real numbers,
        // which holds for a dyadic h and is checked exactly for any other.
        if (lattice_index(g, t1, n) && at_least(lo, t1, g.lo(k - static_cast<int>(n)))) {
            e.m_lo = k - static_cast<int>(n);
        } else {
            e.m_lo = widened_m_lo(g, k, t1);
        }
        if (lattice_index(g, t0, n) && at_most(hi, t0, g.hi(k - static_cast<int>(n)))) {
            e.m_hi = k - static_cast<int>(n);
        } else {
            e.m_hi = static_cast<int>(std::ceil((hi - t0) / g.h + kWiden)) - 1;
        }
        // ring_slots() sizes the ring from widened_m_lo at the longest duration.
        if (e.m_lo < k - ring_span + 1 && e.m_lo >= 0) fail(ROVER_E_INTERNAL, "a successor lies beyond the kept slices");
        e.end = e.m_lo < 0;
        e.m_lo = std::max(e.m_lo, 0);
        e.m_hi = std::min(e.m_hi, g.nT - 1);
        if (e.m_hi >= k) K.self = true;
        if (e.m_hi - e.m_lo + 1 > Entry::kRows) fail(ROVER_E_INTERNAL, "a duration piece reaches more than 4 time cells");
        for (int mc = e.m_lo; mc <= e.m_hi; ++mc) {
            const auto r = static_cast<std::size_t>(mc - e.m_lo);
            battery_rows(g, k, j, act, t0, t1, mc, e.jl[r], e.jh[r]);
        }
        K.entries.push_back(e);
    }
    return K;
}

Geometry make_geometry(const Model &m, double time_step, double battery_step) {
    Geometry g{};
    g.h = time_step;
    g.a = battery_step;
    g.L = m.day_length;
    g.cap = m.battery_capacity;
    g.wl = m.window_low;
    g.wh = m.window_high;
    g.nT = std::max(1, static_cast<int>(std::ceil(g.L / g.h)));
    if ((g.nT - 1) * g.h >= g.L) --g.nT;
    g.nB = std::max(1, static_cast<int>(std::ceil(g.cap / g.a)));
    if ((g.nB - 1) * g.a >= g.cap) --g.nB;
    g.eps = 1e-9 * std::max(1.0, g.L);
    return g;
}

// The slices a successor can reach, counted from the same expression that
// places the successors (widened_m_lo, at or below every piece's m_lo), so
// that the count cannot fall short of a piece by rounding: a duration of
// 0.3 h is 2.9999999999999996 steps of 0.1 h in floating point, and its
// successors reach back 4 slices, not 3.
int ring_slots(const Model &m, const Geometry &g) {
    const double longest = std::max({m.wait_time, m.picture_time_min + m.picture_time_span,
                                     m.spectrometer_time_min + m.spectrometer_time_span,
                                     m.traverse_time_min + m.traverse_time_span});
    int reach = 1;
    for (int k = 0; k < g.nT; ++k) reach = std::max(reach, k - std::max(0, widened_m_lo(g, k, longest)));
    return std::min(g.nT, reach + 1);
}

}  // namespace rover::grid
