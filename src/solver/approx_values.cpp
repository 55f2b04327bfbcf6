#include "solver/approx_values.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "util/error.hpp"
#include "util/parallel.hpp"

namespace rover {

void default_approx_steps(ActionSet actions, double *time_step, double *battery_step) {
    if (actions == ActionSet::macro) {
        *time_step = 1.0 / 32.0;
        *battery_step = 0.1;
    } else {
        *time_step = 0.01;
        *battery_step = 0.05;
    }
}

ApproxGrid approx_grid(const Model &m, const ApproxOptions &o) {
    std::string why;
    if (!lookahead_covers(m, o.actions, &why)) {
        fail(ROVER_E_INVALID_ARGUMENT, "the lookahead policy does not cover a model with " + why);
    }
    double h = o.time_step, a = o.battery_step;
    double dh, da;
    default_approx_steps(o.actions, &dh, &da);
    if (h == 0.0) h = dh;
    if (a == 0.0) a = da;
    if (!(h > 0.0) || !(a > 0.0) || !std::isfinite(h) || !std::isfinite(a)) {
        fail(ROVER_E_INVALID_ARGUMENT, "the lookahead's steps must be positive and finite (0 for the default)");
    }
    const double shortest = std::min({m.picture_time_min, m.spectrometer_time_min, m.traverse_time_min, m.wait_time});
    const double longest_span = std::max({m.picture_time_span, m.spectrometer_time_span, m.traverse_time_span});
    const double nt = std::max(1.0, std::round(m.day_length / h)), nb = std::max(1.0, std::round(m.battery_capacity / a));
    if (nt > 1e6 || nb > 1e6) fail(ROVER_E_INVALID_ARGUMENT, "the lookahead's steps are too fine (over a million nodes per axis)");
    ApproxGrid g{};
    g.time_step = m.day_length / nt;
    g.battery_step = m.battery_capacity / nb;
    if (g.time_step > shortest) {
        fail(ROVER_E_INVALID_ARGUMENT, "the lookahead's time step " + format_double(g.time_step) +
                                           " h is longer than the shortest action duration " + format_double(shortest) +
                                           " h: take a time step of at most that");
    }
    if (longest_span / g.time_step + 8 > kMaxCuts) {
        fail(ROVER_E_INVALID_ARGUMENT, "the lookahead's time step " + format_double(g.time_step) +
                                           " h is too fine for the duration spans (at most " +
                                           std::to_string(kMaxCuts - 8) + " steps per span)");
    }
    g.time_nodes = static_cast<int>(nt) + 1;
    g.battery_nodes = static_cast<int>(nb) + 1;
    g.storage_levels = m.storage_capacity + 1;
    g.row = o.actions == ActionSet::macro ? kMacroRow : kPrimitiveRow;
    return g;
}

std::uint64_t approx_memory_estimate(const Model &m, const ApproxOptions &o) {
    const ApproxGrid g = approx_grid(m, o);
    return static_cast<std::uint64_t>(g.time_nodes) * g.battery_nodes * g.storage_levels * g.row * sizeof(float);
}

namespace {

struct Entry {
    std::size_t at;  // index of the node's (storage 0, row 0)
    double w;
};

// Per thread: the stencils of the four actions at one node, and the
// expectations they give over whole rows.
struct Scratch {
    std::vector<Entry> stencil[4];
    std::vector<double> expect[4];  // per (storage, row); the drive's only for the arrival row
    double end[4];
};

// The Ex of the backup (policy/lookahead.hpp) at node (k, j): each action's
// expectation over every (storage, row) at once, from its stencil.
class NodeEx {
public:
    NodeEx(const ApproxValues &t, const ActionShape *shapes, int k, int j, Scratch &x) : t_(t), x_(x) {
        const Model &m = *t.model;
        const ApproxGrid &g = t.grid;
        const double time = k == g.time_nodes - 1 ? m.day_length : k * g.time_step;
        const double battery = j == g.battery_nodes - 1 ? m.battery_capacity : j * g.battery_step;
        const bool in_window = time <= m.window_high && time >= m.window_low;
        const std::size_t width = static_cast<std::size_t>(g.storage_levels) * g.row;
        for (int a = 0; a < 4; ++a) {
            afford_[a] = in_window || battery >= shapes[a].largest_energy;
            std::vector<Entry> &st = x.stencil[a];
            st.clear();
            auto add = [&](int kk, int jj, double w) {
                if (w == 0.0) return;
                const std::size_t at = g.index(kk, jj, 0);
                const std::size_t from = st.size() > 8 ? st.size() - 8 : 0;
                for (std::size_t e = st.size(); e-- > from;) {
                    if (st[e].at == at) {
                        st[e].w += w;
                        return;
                    }
                }
                st.push_back({at, w});
            };
            x.end[a] = expect_action(m, g, shapes[a], time, battery, [&](double t1, double b1, double w) {
                NodeWeights nw = node_weights(g, t1, b1);
                // Rounding may put a successor a hair above node k - 1:
                // it is read there, never at the node being computed.
                if (nw.k + 1 >= k) {
                    nw.k = k - 1;
                    nw.ft = 0.0;
                }
                add(nw.k, nw.j, w * (1.0 - nw.ft) * (1.0 - nw.fb));
                add(nw.k, nw.j + 1, w * (1.0 - nw.ft) * nw.fb);
                add(nw.k + 1, nw.j, w * nw.ft * (1.0 - nw.fb));
                add(nw.k + 1, nw.j + 1, w * nw.ft * nw.fb);
            });
            std::vector<double> &ev = x.expect[a];
            const float *v = t.values.data();
            if (a == kDrive) {
                const int r = arrival_row();
                ev.assign(static_cast<std::size_t>(g.storage_levels), 0.0);
                for (const Entry &e : st) {
                    for (int s = 0; s < g.storage_levels; ++s) ev[static_cast<std::size_t>(s)] += e.w * v[e.at + static_cast<std::size_t>(s) * g.row + r];
                }
                continue;
            }
            ev.assign(width, 0.0);
            double *out = ev.data();
            for (const Entry &e : st) {
                const float *in = v + e.at;
                const double w = e.w;
                for (std::size_t i = 0; i < width; ++i) out[i] += w * in[i];
            }
        }
    }
    bool affordable(int a) const { return afford_[a]; }
    double end(int a) const { return x_.end[a]; }
    double E(int a, int s, int r) const {
        if (a == kDrive) return x_.expect[a][static_cast<std::size_t>(s)];
        return x_.expect[a][static_cast<std::size_t>(s) * t_.grid.row + static_cast<std::size_t>(r)];
    }

private:
    int arrival_row() const { return t_.actions == ActionSet::macro ? kMacroArrival : kPrimitiveArrival; }
    const ApproxValues &t_;
    Scratch &x_;
    bool afford_[4];
};

// Node k = 0: the day has ended (the limit T -> 0+: every action ends it),
// the site is paid as if left.
void day_end_rows(const Model &m, ApproxValues &t) {
    const ApproxGrid &g = t.grid;
    for (int j = 0; j < g.battery_nodes; ++j) {
        for (int s = 0; s < g.storage_levels; ++s) {
            float *row = t.values.data() + g.index(0, j, s);
            if (t.actions == ActionSet::primitive) {
                double w = 0.0;
                for (int p = 0; p < 3; ++p)
                    for (int gg = 0; gg < 2; ++gg)
                        for (int d = 0; d < 3; ++d)
                            for (int i = 0; i < 10; ++i) {
                                row[primitive_local(p, gg, d, i)] = static_cast<float>(i * m.reward[p][gg]);
                                if (p == 0 && gg == 0) w += i * m.reward[0][0];
                            }
                row[kPrimitiveArrival] = static_cast<float>(w / 30.0);
                continue;
            }
            row[kMacroArrival] = static_cast<float>(4.5 * m.reward[0][0]);
            row[kMacroLeave] = 0.0f;
            for (int ph = 0; ph < kMacroPhases; ++ph) {
                const int p = ph < 6 ? ph / 3 : (ph - 6) / 3;
                row[macro_phi(ph)] = static_cast<float>(m.reward[p][0]);
                row[macro_psi(ph)] = 0.0f;
            }
        }
    }
}

void primitive_node(const Model &m, const NodeEx &ex, const ApproxGrid &g, float *out) {
    for (int s = 0; s < g.storage_levels; ++s) {
        float *row = out + static_cast<std::size_t>(s) * g.row;
        double w = 0.0;
        for (int p = 0; p < 3; ++p)
            for (int gg = 0; gg < 2; ++gg)
                for (int d = 0; d < 3; ++d)
                    for (int i = 0; i < 10; ++i) {
                        double q[4];
                        primitive_backup(m, ex, s, p, gg, d, i, q);
                        const double v = std::max(std::max(q[0], q[1]), std::max(q[2], q[3]));
                        row[primitive_local(p, gg, d, i)] = static_cast<float>(v);
                        if (p == 0 && gg == 0) w += v;
                    }
        row[kPrimitiveArrival] = static_cast<float>(w / 30.0);
    }
}

void macro_node(const Model &m, const NodeEx &ex, const ApproxGrid &g, float *out) {
    for (int s = 0; s < g.storage_levels; ++s) {
        float *row = out + static_cast<std::size_t>(s) * g.row;
        const double lw = macro_leave(ex, s);
        double phi[kMacroPhases], psi[kMacroPhases];
        for (int ph = 0; ph < kMacroPhases; ++ph) macro_phase(m, ex, s, ph, phi[ph], psi[ph]);
        double w = 0.0;
        for (int d = 0; d < 3; ++d) {
            const int st = macro_start_phase(s, d);
            for (int i = 0; i < 10; ++i) w += std::max(i * m.reward[0][0] + lw, i * phi[st] + psi[st]);
        }
        row[kMacroArrival] = static_cast<float>(w / 30.0);
        row[kMacroLeave] = static_cast<float>(lw);
        for (int ph = 0; ph < kMacroPhases; ++ph) {
            row[macro_phi(ph)] = static_cast<float>(phi[ph]);
            row[macro_psi(ph)] = static_cast<float>(psi[ph]);
        }
    }
}

}  // namespace

ApproxValuesPtr approx_values(const ModelPtr &model, const ApproxOptions &o) {
    const auto t0 = std::chrono::steady_clock::now();
    const Model &m = *model;
    auto t = std::make_shared<ApproxValues>();
    t->model = model;
    t->actions = o.actions;
    t->grid = approx_grid(m, o);
    const ApproxGrid &g = t->grid;
    t->values.resize(static_cast<std::size_t>(g.time_nodes) * g.battery_nodes * g.storage_levels * g.row);
    day_end_rows(m, *t);
    const ActionShape shapes[4] = {drive_shape(m), picture_shape(m), spectrometer_shape(m), wait_shape(m)};
    ThreadTeam team(resolve_threads(o.threads));
    const std::size_t node = static_cast<std::size_t>(g.storage_levels) * g.row;
    for (int k = 1; k < g.time_nodes; ++k) {
        const double time = k == g.time_nodes - 1 ? m.day_length : k * g.time_step;
        // Inside the window the battery does not matter: one node, copied.
        const bool in_window = time <= m.window_high && time >= m.window_low;
        const int top = g.battery_nodes - 1;
        const std::uint64_t blocks = in_window ? 1 : static_cast<std::uint64_t>(g.battery_nodes);
        team.run(blocks, [&](std::uint64_t b) {
            thread_local Scratch scratch;  // only sizes carry over between nodes
            const int j = in_window ? top : static_cast<int>(b);
            NodeEx ex(*t, shapes, k, j, scratch);
            float *out = t->values.data() + g.index(k, j, 0);
            if (o.actions == ActionSet::primitive) primitive_node(m, ex, g, out);
            else macro_node(m, ex, g, out);
        });
        if (in_window) {
            const float *src = t->values.data() + g.index(k, top, 0);
            for (int j = 0; j < top; ++j) std::copy(src, src + node, t->values.data() + g.index(k, j, 0));
        }
        if (o.progress && !o.progress(static_cast<double>(k) / (g.time_nodes - 1))) {
            fail(ROVER_E_CANCELLED, "the lookahead's value pass was cancelled");
        }
    }
    t->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return t;
}

}  // namespace rover
