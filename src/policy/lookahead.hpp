// The lookahead policy of a solve: at the exact continuous state it takes a
// one-step Bellman lookahead over the action's duration and outcomes, with
// the successors' values interpolated (bilinearly in time remaining and
// battery) in an approximate value table (src/solver/approx_values.hpp
// fills it in). The table lives here, in the policy layer, because the
// policy reads it, as the solver policy reads its Solution; and the one-step
// backup is here too, because the pass that fills the table applies the
// very same backup at the grid's nodes (docs/solver.md, "The lower bound").
//
// Covered: the base model (K = 1, rho = 0, the difficulty observed), both
// action sets; the macro set also needs investigate_max_spectrometer_runs 0.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "policy/solution.hpp"
#include "sim/model.hpp"
#include "sim/simulator.hpp"

namespace rover {

// The nodes: time node k at T = k * time_step (k = 0 .. time_nodes - 1,
// the last at the day's length), battery node j at B = j * battery_step
// (the last at the capacity); both steps divide their range exactly.
struct ApproxGrid {
    double time_step, battery_step;
    int time_nodes, battery_nodes, storage_levels;
    int row;  // values per (node, storage level)

    std::size_t index(int k, int j, int s) const {
        return ((static_cast<std::size_t>(k) * battery_nodes + j) * storage_levels + s) * row;
    }
};

// Rows of the primitive table: V per primitive_local() l (180), then W.
inline constexpr int kPrimitiveRow = 181;
inline constexpr int kPrimitiveArrival = 180;
// Rows of the macro table: W, LW, then per forced-action state m (picture
// phase p = 0, 1 and spectrometer phase p = 0, 1, 2, each per difficulty)
// the expected factor Phi (the site is paid importance x Phi) and the
// expected value of what follows Psi (docs/solver.md, "The lower bound").
inline constexpr int kMacroArrival = 0;
inline constexpr int kMacroLeave = 1;
inline constexpr int kMacroPhases = 15;
inline constexpr int kMacroRow = 2 + 2 * kMacroPhases;
inline int macro_picture_phase(int p, int d) { return p * 3 + d; }       // p = 0, 1
inline int macro_spectrometer_phase(int p, int d) { return 6 + p * 3 + d; }  // p = 0, 1, 2
inline int macro_phi(int m) { return 2 + 2 * m; }
inline int macro_psi(int m) { return 3 + 2 * m; }

struct ApproxValues {
    ModelPtr model;
    ActionSet actions;
    ApproxGrid grid;
    std::vector<float> values;  // grid.index(k, j, s) + r
    double seconds = 0.0;       // the pass's time

    float at(int k, int j, int s, int r) const { return values[grid.index(k, j, s) + static_cast<std::size_t>(r)]; }
    std::uint64_t bytes() const { return values.size() * sizeof(float); }
};

using ApproxValuesPtr = std::shared_ptr<const ApproxValues>;

// Whether the lookahead covers the model and action set; if not, `why`
// says which parameter is outside its reach.
bool lookahead_covers(const Model &m, ActionSet actions, std::string *why);

// The actions' geometry, as docs/model.md defines them.
struct ActionShape {
    double time_min, time_span;  // uniform on [min, min + span]; span 0: a fixed duration
    double energy;               // the action's energy (the drive: its rate, see proportional)
    double recharge;             // Ah/h outside the window
    bool proportional;           // the drive: energy = rate x tau
    double largest_energy;       // what affordability tests
};
ActionShape picture_shape(const Model &m);
ActionShape spectrometer_shape(const Model &m);
ActionShape drive_shape(const Model &m);
ActionShape wait_shape(const Model &m);

// The battery after an action of duration tau from (t0, b), exactly the
// simulator's update (docs/model.md, "The solar window").
double battery_after(const Model &m, const ActionShape &a, double t0, double b, double tau);

inline constexpr int kMaxCuts = 256;

// The expectation over an action's duration: calls visit(t1, b1, weight)
// at quadrature points whose weights sum to the probability that the day
// does not end during the action, and returns that the day ends. The
// duration is split at the successor's time nodes, at the window's edges,
// at the day's end and, for the drive, at the battery nodes, and each part
// takes the 2-point Gauss-Legendre rule: exact for a bilinear interpolant
// along a straight successor path (every part but the instruments' runs
// from inside the window to after it, whose battery is not affine in tau).
template <class Visit>
double expect_action(const Model &m, const ApproxGrid &g, const ActionShape &a, double t0, double b0, Visit &&visit);

// The interpolation weights of a continuous (t, b): the lower nodes and
// the weights of the upper ones.
struct NodeWeights {
    int k, j;
    double ft, fb;
};
inline NodeWeights node_weights(const ApproxGrid &g, double t, double b) {
    NodeWeights w;
    const double x = t / g.time_step, y = b / g.battery_step;
    w.k = std::min(static_cast<int>(x), g.time_nodes - 2);
    w.j = std::min(static_cast<int>(y), g.battery_nodes - 2);
    if (w.k < 0) w.k = 0;
    if (w.j < 0) w.j = 0;
    w.ft = std::clamp(x - w.k, 0.0, 1.0);
    w.fb = std::clamp(y - w.j, 0.0, 1.0);
    return w;
}

// The one-step backup, written once for the pass (at a node, over whole
// rows) and the policy (at the exact state): Ex gives, per action a
// (numbered as Action: leave's drive 0, picture 1, spectrometer 2, wait 3),
// affordable(a), end(a) (the probability that the day ends during it) and
// E(a, s, r), the expected interpolated value of row r at storage s over
// the successors of the part of the duration that stays in the day.
inline constexpr int kDrive = 0, kPicture = 1, kSpectrometer = 2, kWait = 3;

// Q of the four primitive actions at local (p, g, d, i) and storage s.
template <class Ex>
void primitive_backup(const Model &m, Ex &ex, int s, int p, int g, int d, int i, double q[4]) {
    const double site = i * m.reward[p][g];
    const int here = primitive_local(p, g, d, i);
    const double wait = ex.E(kWait, s, here) + ex.end(kWait) * site;
    q[kWait] = wait;
    q[kDrive] = ex.affordable(kDrive) ? site + ex.E(kDrive, s, kPrimitiveArrival) : wait;
    if (s > 0 && ex.affordable(kPicture)) {
        const int next = primitive_local(std::min(p + 1, 2), g, d, i);
        const double fill = m.picture_storage_probability;
        q[kPicture] = (1.0 - fill) * ex.E(kPicture, s, next) + fill * ex.E(kPicture, s - 1, next) +
                      ex.end(kPicture) * site;
    } else {
        q[kPicture] = wait;
    }
    if (ex.affordable(kSpectrometer)) {
        const double sd = m.spectrometer_success[d];
        q[kSpectrometer] = sd * ex.E(kSpectrometer, s, primitive_local(p, 1, d, i)) +
                           (1.0 - sd) * ex.E(kSpectrometer, s, here) + ex.end(kSpectrometer) * site;
    } else {
        q[kSpectrometer] = wait;
    }
}

// The macro's leave mode LW at storage s: drive when the battery allows, else wait.
template <class Ex>
double macro_leave(Ex &ex, int s) {
    return ex.affordable(kDrive) ? ex.E(kDrive, s, kMacroArrival) : ex.E(kWait, s, kMacroLeave);
}

// The forced action of phase state ph (p, d) at storage s: (Phi, Psi).
// A picture-phase state with no free storage is its spectrometer phase.
template <class Ex>
void macro_phase(const Model &m, Ex &ex, int s, int ph, double &phi, double &psi) {
    const bool picture = ph < 6;
    const int p = picture ? ph / 3 : (ph - 6) / 3, d = ph % 3;
    if (picture && s == 0) {
        macro_phase(m, ex, s, macro_spectrometer_phase(p, d), phi, psi);
        return;
    }
    const int a = picture ? kPicture : kSpectrometer;
    const double paid = m.reward[p][0];  // what the site is paid if the day ends now
    if (!ex.affordable(a)) {
        const double end = ex.end(kWait);
        phi = ex.E(kWait, s, macro_phi(ph)) + end * paid;
        psi = ex.E(kWait, s, macro_psi(ph));
        return;
    }
    const double end = ex.end(a);
    if (picture) {
        const int p1 = p + 1;
        auto next = [&](int s1) { return p1 < 2 && s1 > 0 ? macro_picture_phase(p1, d) : macro_spectrometer_phase(p1, d); };
        const double fill = m.picture_storage_probability;
        const int n0 = next(s), n1 = next(s - 1);
        phi = (1.0 - fill) * ex.E(a, s, macro_phi(n0)) + fill * ex.E(a, s - 1, macro_phi(n1)) + end * paid;
        psi = (1.0 - fill) * ex.E(a, s, macro_psi(n0)) + fill * ex.E(a, s - 1, macro_psi(n1));
        return;
    }
    const double sd = m.spectrometer_success[d];
    phi = sd * (1.0 - end) * m.reward[p][1] + (1.0 - sd) * ex.E(a, s, macro_phi(ph)) + end * paid;
    psi = sd * ex.E(a, s, kMacroLeave) + (1.0 - sd) * ex.E(a, s, macro_psi(ph));
}

// The phase an investigation starts in.
inline int macro_start_phase(int s, int d) { return s > 0 ? macro_picture_phase(0, d) : macro_spectrometer_phase(0, d); }

// The lookahead policy over a table (macro: the arrival choice; primitive:
// the four actions).
struct LookaheadPolicy {
    ApproxValuesPtr table;
    // The interpolated value of row r at (t, b, s).
    double value(double t, double b, int s, int r) const;
    // Q values at the exact state: macro {leave, investigate}; primitive
    // indexed by Action.
    void macro_q(const State &s, double q[2]) const;
    void primitive_q(const State &s, double q[4]) const;
    Choice choose(const State &s) const;
    Action act(const State &s) const;
};

// ---- the template's definition ----

template <class Visit>
double expect_action(const Model &m, const ApproxGrid &g, const ActionShape &a, double t0, double b0, Visit &&visit) {
    if (a.time_span <= 0.0) {
        const double tau = a.time_min;
        if (tau >= t0) return 1.0;
        visit(t0 - tau, battery_after(m, a, t0, b0, tau), 1.0);
        return 0.0;
    }
    const double lo = a.time_min, hi = a.time_min + a.time_span;
    // The parts' ends in tau (kMaxCuts bounds the span over the time step:
    // approx_values() checks it before it builds a table).
    double cut[kMaxCuts];
    int n = 0;
    cut[n++] = lo;
    cut[n++] = hi;
    auto add = [&](double tau) {
        if (tau > lo && tau < hi && n < kMaxCuts) cut[n++] = tau;
    };
    add(t0);
    add(t0 - m.window_high);
    add(t0 - m.window_low);
    const double h = g.time_step;
    const int m_hi = static_cast<int>(std::floor((t0 - lo) / h)), m_lo = static_cast<int>(std::ceil((t0 - hi) / h));
    for (int k = std::max(m_lo, 1); k <= m_hi; ++k) add(t0 - k * h);
    std::sort(cut, cut + n);
    const double inv_span = 1.0 / a.time_span;
    const double r3 = 0.57735026918962576451;  // 1 / sqrt(3)
    double end = 0.0;
    auto gauss = [&](double u, double v) {
        const double c = 0.5 * (u + v), r = 0.5 * (v - u) * r3, w = 0.5 * (v - u) * inv_span;
        const double t1 = c - r, t2 = c + r;
        visit(t0 - t1, battery_after(m, a, t0, b0, t1), w);
        visit(t0 - t2, battery_after(m, a, t0, b0, t2), w);
    };
    for (int c = 0; c + 1 < n; ++c) {
        const double u = cut[c], v = cut[c + 1];
        if (!(v > u)) continue;
        if (0.5 * (u + v) >= t0) {
            end += (v - u) * inv_span;
            continue;
        }
        if (!a.proportional) {
            gauss(u, v);
            continue;
        }
        // The drive's battery is affine in tau on this part: split it
        // where it crosses a battery node.
        const double bu = battery_after(m, a, t0, b0, u + 0.25 * (v - u));
        const double bv = battery_after(m, a, t0, b0, u + 0.75 * (v - u));
        const double slope = (bv - bu) / (0.5 * (v - u));
        double start = u;
        if (slope < 0.0) {
            const double b_start = bu - slope * 0.25 * (v - u), b_end = bv + slope * 0.25 * (v - u);
            const double step = g.battery_step;
            for (int j = static_cast<int>(std::floor(b_start / step)); j * step > b_end && j >= 0; --j) {
                const double tau = u + (j * step - b_start) / slope;
                if (tau > start && tau < v) {
                    gauss(start, tau);
                    start = tau;
                }
            }
        }
        gauss(start, v);
    }
    return end;
}

}  // namespace rover
