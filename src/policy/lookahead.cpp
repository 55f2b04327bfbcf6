#include "policy/lookahead.hpp"

#include <algorithm>

#include "util/error.hpp"

namespace rover {

bool lookahead_covers(const Model &m, ActionSet actions, std::string *why) {
    auto no = [&](const char *reason) {
        if (why) *why = reason;
        return false;
    };
    if (m.candidate_sites != 1) return no("candidate_sites > 1 (the choice of candidate)");
    if (m.candidate_importance_correlation != 0.0) return no("candidate_importance_correlation > 0");
    if (m.hidden_difficulty != 0) return no("hidden_difficulty = 1 (the belief)");
    if (actions == ActionSet::macro && m.max_spectrometer_runs != 0) {
        return no("investigate_max_spectrometer_runs > 0 (the macro's count of runs)");
    }
    return true;
}

ActionShape picture_shape(const Model &m) {
    return {m.picture_time_min, m.picture_time_span, m.picture_energy, 0.0, false, m.picture_energy};
}
ActionShape spectrometer_shape(const Model &m) {
    return {m.spectrometer_time_min, m.spectrometer_time_span, m.spectrometer_energy, 0.0, false, m.spectrometer_energy};
}
ActionShape drive_shape(const Model &m) {
    return {m.traverse_time_min, m.traverse_time_span, m.traverse_energy_rate, 0.0, true, m.traverse_energy_max};
}
ActionShape wait_shape(const Model &m) { return {m.wait_time, 0.0, 0.0, m.wait_recharge_rate, false, 0.0}; }

double battery_after(const Model &m, const ActionShape &a, double t0, double b, double tau) {
    const double t1 = t0 > tau ? t0 - tau : 0.0;
    const double cap = m.battery_capacity;
    const double energy = a.proportional ? a.energy * tau : a.energy;
    if (t0 > m.window_high) {
        const double net = a.recharge - energy / tau;
        b = std::clamp(b + net * (t0 - std::max(t1, m.window_high)), 0.0, cap);
    }
    if (t0 >= m.window_low && t1 <= m.window_high) b = cap;
    if (t1 < m.window_low) {
        const double net = a.recharge - energy / tau;
        b = std::clamp(b + net * (std::min(t0, m.window_low) - t1), 0.0, cap);
    }
    return b;
}

namespace {

// The quadrature points of one action from the exact state, kept so that
// every row the backup reads is interpolated at the same points.
struct Points {
    int n = 0;
    double end = 0.0;
    NodeWeights at[2 * kMaxCuts];
    double w[2 * kMaxCuts];
};

// The Ex of the backup at an exact state (policy/lookahead.hpp).
class PointEx {
public:
    PointEx(const ApproxValues &t, double time, double battery) : t_(t), time_(time), battery_(battery) {
        const Model &m = *t.model;
        in_window_ = time <= m.window_high && time >= m.window_low;
        shape_[kDrive] = drive_shape(m);
        shape_[kPicture] = picture_shape(m);
        shape_[kSpectrometer] = spectrometer_shape(m);
        shape_[kWait] = wait_shape(m);
    }
    bool affordable(int a) const { return in_window_ || battery_ >= shape_[a].largest_energy; }
    double end(int a) { return points(a).end; }
    double E(int a, int s, int r) {
        const Points &p = points(a);
        const ApproxGrid &g = t_.grid;
        const float *v = t_.values.data();
        const std::size_t dj = static_cast<std::size_t>(g.storage_levels) * g.row;
        const std::size_t dk = dj * g.battery_nodes;
        double sum = 0.0;
        for (int q = 0; q < p.n; ++q) {
            const NodeWeights &nw = p.at[q];
            const float *c = v + g.index(nw.k, nw.j, s) + r;
            const double lo = (1.0 - nw.fb) * c[0] + nw.fb * c[dj];
            const double hi = (1.0 - nw.fb) * c[dk] + nw.fb * c[dk + dj];
            sum += p.w[q] * ((1.0 - nw.ft) * lo + nw.ft * hi);
        }
        return sum;
    }

private:
    const Points &points(int a) {
        Points &p = points_[a];
        if (!done_[a]) {
            done_[a] = true;
            const ApproxGrid &g = t_.grid;
            p.end = expect_action(*t_.model, g, shape_[a], time_, battery_, [&](double t1, double b1, double w) {
                p.at[p.n] = node_weights(g, t1, b1);
                p.w[p.n] = w;
                ++p.n;
            });
        }
        return p;
    }

    const ApproxValues &t_;
    double time_, battery_;
    bool in_window_;
    ActionShape shape_[4];
    bool done_[4] = {false, false, false, false};
    Points points_[4];
};

}  // namespace

double LookaheadPolicy::value(double t, double b, int s, int r) const {
    const ApproxGrid &g = table->grid;
    const NodeWeights nw = node_weights(g, t, b);
    auto at = [&](int k, int j) { return static_cast<double>(table->at(k, j, s, r)); };
    const double lo = (1.0 - nw.fb) * at(nw.k, nw.j) + nw.fb * at(nw.k, nw.j + 1);
    const double hi = (1.0 - nw.fb) * at(nw.k + 1, nw.j) + nw.fb * at(nw.k + 1, nw.j + 1);
    return (1.0 - nw.ft) * lo + nw.ft * hi;
}

void LookaheadPolicy::macro_q(const State &st, double q[2]) const {
    const Model &m = *table->model;
    PointEx ex(*table, st.time, st.battery);
    const int s = std::clamp(st.storage, 0, table->grid.storage_levels - 1);
    q[0] = st.importance * m.reward[0][0] + macro_leave(ex, s);
    double phi, psi;
    macro_phase(m, ex, s, macro_start_phase(s, st.difficulty), phi, psi);
    q[1] = st.importance * phi + psi;
}

void LookaheadPolicy::primitive_q(const State &st, double q[4]) const {
    PointEx ex(*table, st.time, st.battery);
    const int s = std::clamp(st.storage, 0, table->grid.storage_levels - 1);
    primitive_backup(*table->model, ex, s, st.pictures, st.spectrometer ? 1 : 0, st.difficulty, st.importance, q);
}

Choice LookaheadPolicy::choose(const State &s) const {
    if (table->actions == ActionSet::primitive) {
        fail(ROVER_E_INVALID_ARGUMENT,
             "a primitive-action lookahead policy chooses primitive actions, not leave/investigate (use rover_policy_act)");
    }
    double q[2];
    macro_q(s, q);
    return q[1] > q[0] ? Choice::investigate : Choice::leave;
}

Action LookaheadPolicy::act(const State &s) const {
    if (table->actions == ActionSet::macro) {
        if (choose(s) == Choice::leave) return Action::leave;
        if (s.pictures < 2 && s.storage > 0) return Action::picture;
        return s.spectrometer ? Action::leave : Action::spectrometer;
    }
    double q[4];
    primitive_q(s, q);
    int best = kDrive;
    for (int a = 1; a < 4; ++a) {
        if (q[a] > q[best]) best = a;
    }
    return static_cast<Action>(best);
}

}  // namespace rover
