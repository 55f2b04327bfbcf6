#include "solver/solver.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "solver/grid.hpp"
#include "util/memory.hpp"
#include "util/parallel.hpp"
#include "util/error.hpp"

namespace rover {

using namespace grid;

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr int kPrimitiveLocals = 180;  // 3 pictures x 2 spectrometer x 3 difficulty x 10 importance
// With the difficulty observed; with it hidden the 3 difficulties become
// the belief states (Beliefs below), and the counts grow with them.
constexpr int kTypes = 30;             // arrival types a * 10 + i (difficulty or indication a)

// The belief states of the local state (docs/solver.md, "Hidden
// difficulty"). Observed: the 3 difficulties. Hidden: the indication x and
// the failed runs n < N (index x N + n), then the 3 known difficulties
// (3 N + d: the start site, and the cap's revealed difficulty).
struct Beliefs {
    bool hidden = false;
    int n = 3;     // belief states
    int runs = 0;  // N
    std::vector<double> success;               // P(satisfactory data) per belief state
    std::vector<int> fail_to;                  // the belief after a failed run; -1: the cap
    std::vector<std::array<double, 3>> cap;    // the posterior at n = N, where fail_to is -1
    std::array<int, 3> arrival{};              // the belief on arrival, per indication (difficulty)
    std::vector<int> choice;                   // macro arrival choices: their belief states
    int start = 0;                             // the belief at the start site
    int known(int d) const { return hidden ? 3 * runs + d : d; }
};

// The simulator's normalise (docs/model.md, "Hidden difficulty"); a belief
// that cannot occur (all weights 0) is made uniform so that it stays finite.
void normalise(std::array<double, 3> &w) {
    const double t = (w[0] + w[1]) + w[2];
    if (!(t > 0.0) || !std::isfinite(t)) {
        w = {1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0};
        return;
    }
    for (double &x : w) x /= t;
}

Beliefs make_beliefs(const Model &m, int runs) {
    Beliefs b;
    const double *sd = m.spectrometer_success;
    if (!m.hidden_difficulty) {
        b.success = {sd[0], sd[1], sd[2]};
        b.fail_to = {0, 1, 2};
        b.cap.assign(3, {0.0, 0.0, 0.0});
        b.arrival = {0, 1, 2};
        b.choice = {0, 1, 2};
        b.start = m.start_difficulty;
        return b;
    }
    b.hidden = true;
    b.runs = runs;
    b.n = 3 * runs + 3;
    b.success.assign(static_cast<std::size_t>(b.n), 0.0);
    b.fail_to.assign(static_cast<std::size_t>(b.n), 0);
    b.cap.assign(static_cast<std::size_t>(b.n), {0.0, 0.0, 0.0});
    const double q = m.difficulty_indication_accuracy, o = (1.0 - q) / 2.0;
    for (int x = 0; x < 3; ++x) {
        std::array<double, 3> w{};
        for (int d = 0; d < 3; ++d) w[static_cast<std::size_t>(d)] = d == x ? q : o;
        normalise(w);
        for (int n = 0; n < runs; ++n) {
            const int beta = x * runs + n;
            b.success[static_cast<std::size_t>(beta)] = (w[0] * sd[0] + w[1] * sd[1]) + w[2] * sd[2];
            for (int d = 0; d < 3; ++d) w[static_cast<std::size_t>(d)] *= 1.0 - sd[d];
            normalise(w);
            if (n + 1 < runs) {
                b.fail_to[static_cast<std::size_t>(beta)] = beta + 1;
            } else {
                b.fail_to[static_cast<std::size_t>(beta)] = -1;
                b.cap[static_cast<std::size_t>(beta)] = w;
            }
        }
        b.arrival[static_cast<std::size_t>(x)] = x * runs;
    }
    for (int d = 0; d < 3; ++d) {
        const int beta = 3 * runs + d;
        b.success[static_cast<std::size_t>(beta)] = sd[d];
        b.fail_to[static_cast<std::size_t>(beta)] = beta;  // a known difficulty stays known
    }
    b.choice = {0, runs, 2 * runs, 3 * runs, 3 * runs + 1, 3 * runs + 2};
    b.start = 3 * runs + m.start_difficulty;
    return b;
}

// An outcome of one candidate: its bound, its probability with the
// importance uniform, and its importance.
struct Outcome {
    double v, p;
    int i;
    bool operator<(const Outcome &o) const { return v < o.v || (v == o.v && (p < o.p || (p == o.p && i < o.i))); }
};

// E[max of K independent draws] of a finite distribution, given sorted,
// exactly: z_1 + sum over m >= 2 of (z_m - z_{m-1}) P(max > z_{m-1}),
// P(max > z) = 1 - F(z)^K (docs/solver.md, "Candidate sites"). With i0 >= 0
// the importance is that of the site left (i0) with probability rho: each
// outcome's probability is scaled by (1 - rho) + 10 rho [i = i0].
double expected_max(const std::vector<Outcome> &vp, int K, double rho, int i0) {
    auto weight = [&](const Outcome &x) {
        return i0 < 0 ? x.p : x.p * ((1.0 - rho) + (x.i == i0 ? 10.0 * rho : 0.0));
    };
    double total = 0.0;
    for (const auto &x : vp) total += weight(x);
    double F = 0.0, e = vp.front().v;
    for (std::size_t r = 1; r < vp.size(); ++r) {
        F += weight(vp[r - 1]);
        e += (vp[r].v - vp[r - 1].v) * (1.0 - std::pow(std::min(1.0, F / total), K));
    }
    return e;
}

void check_options(const Model &m, const SolverOptions &o) {
    if (!(std::isfinite(o.time_step) && o.time_step > 0.0)) {
        fail(ROVER_E_INVALID_ARGUMENT, "time_step = " + format_double(o.time_step) + " must be positive and finite");
    }
    if (!(std::isfinite(o.battery_step) && o.battery_step > 0.0)) {
        fail(ROVER_E_INVALID_ARGUMENT,
             "battery_step = " + format_double(o.battery_step) + " must be positive and finite");
    }
    if (o.actions != ActionSet::macro && o.actions != ActionSet::primitive) {
        fail(ROVER_E_INVALID_ARGUMENT, "unknown action set");
    }
    if (m.hidden_difficulty != 0 && !(o.belief_runs >= 1 && o.belief_runs <= 64)) {
        fail(ROVER_E_INVALID_ARGUMENT, "belief_runs = " + std::to_string(o.belief_runs) + " is outside [1, 64]");
    }
    if (o.actions == ActionSet::macro && m.max_spectrometer_runs != 0) {
        fail(ROVER_E_INVALID_ARGUMENT,
             "the macro solver needs investigate_max_spectrometer_runs = 0 (a run limit would add the run count to the "
             "state)");
    }
    const double shortest = std::min({m.picture_time_min, m.spectrometer_time_min, m.traverse_time_min, m.wait_time});
    if (o.time_step > shortest) {
        fail(ROVER_E_INVALID_ARGUMENT,
             "time_step = " + format_double(o.time_step) + " h is longer than the shortest action duration (" +
                 format_double(shortest) +
                 " h): an action could end in the cell it started from, which the bound does not cover "
                 "(docs/solver.md)");
    }
    const double cells = std::ceil(m.day_length / o.time_step) * std::ceil(m.battery_capacity / o.battery_step);
    if (!(cells < 4e9)) {
        fail(ROVER_E_LIMIT, "the grid has " + format_double(cells) + " (time, battery) cells, more than 4e9");
    }
}

Geometry geometry(const Model &m, const SolverOptions &o) { return make_geometry(m, o.time_step, o.battery_step); }

}  // namespace

GridSteps solver_preset(ActionSet actions, Precision precision) {
    // Powers of two in time, so that the cell edges, the window's edges and
    // the 0.25 h wait are exact (step 2 of the bound's argument).
    if (precision == Precision::standard) return {1.0 / 32.0, 0.1};
    // The finest time step whose solve stays within about 1.4 GB (the
    // estimate: 754 MB macro, 1,348 MB primitive): the time step is the
    // larger share of the bound's excess (docs/solver.md, "Where the gap
    // comes from").
    return actions == ActionSet::macro ? GridSteps{1.0 / 512.0, 0.025} : GridSteps{1.0 / 256.0, 0.025};
}

std::uint64_t solver_cells(const Model &m, const SolverOptions &o) {
    check_options(m, o);
    const Geometry g = geometry(m, o);
    return static_cast<std::uint64_t>(g.nT) * g.nB * (static_cast<std::uint64_t>(m.storage_capacity) + 1);
}

std::uint64_t solver_memory_estimate(const Model &m, const SolverOptions &o) {
    check_options(m, o);
    const Geometry g = geometry(m, o);
    const std::uint64_t NS = static_cast<std::uint64_t>(m.storage_capacity) + 1;
    const std::uint64_t cells = static_cast<std::uint64_t>(g.nT) * g.nB * NS;
    const bool prim = o.actions == ActionSet::primitive;
    const std::uint64_t nb = static_cast<std::uint64_t>(m.hidden_difficulty ? 3 * o.belief_runs + 3 : 3);
    const std::uint64_t locals = (prim ? 60 : 30) * nb;
    const std::uint64_t choices = prim ? locals : 10 * (m.hidden_difficulty ? 6 : 3);
    const std::uint64_t slot = static_cast<std::uint64_t>(g.nB) * NS * locals * sizeof(double);
    std::uint64_t bytes = (static_cast<std::uint64_t>(ring_slots(m, g)) + 1) * slot;  // ring + scratch
    bytes += cells * choices;                                                           // the policy
    // A correlated importance: the departure's values (CL, LW) per importance of the site left.
    const std::uint64_t ni = m.candidate_importance_correlation > 0.0 ? 10 : 1;
    bytes += cells * sizeof(double) * (prim ? 1 : 1 + ni);                                // W (and LW)
    // Scratch W, CL (and LW).
    bytes += static_cast<std::uint64_t>(g.nB) * NS * sizeof(double) * (prim ? 1 + ni : 1 + 3 * ni);
    if (m.candidate_sites > 1 || ni > 1) {
        // The arrival values per type: a ring + scratch for the bound, a float table for the policy.
        bytes += (static_cast<std::uint64_t>(ring_slots(m, g)) + 1) * g.nB * NS * kTypes * sizeof(double);
        bytes += cells * kTypes * sizeof(float);
    }
    return bytes;
}

Solution solve(const Model &m, const SolverOptions &o) {
    const std::uint64_t bytes = solver_memory_estimate(m, o);
    if (bytes > o.memory_limit) {
        fail(ROVER_E_LIMIT, "the grid needs about " + std::to_string(bytes / 1000000) + " MB (" +
                                std::to_string(bytes) + " bytes), more than the limit of " +
                                std::to_string(o.memory_limit / 1000000) + " MB: take coarser steps");
    }
    const Geometry g = geometry(m, o);
    const bool prim = o.actions == ActionSet::primitive;
    const int NS = m.storage_capacity + 1;
    const Beliefs bel = make_beliefs(m, o.belief_runs);
    const int NBel = bel.n;
    // Strides of the local index: primitive l = ((p * 2 + g) * NBel + beta) * 10 + i,
    // macro (investigating, g = no) l = (p * NBel + beta) * 10 + i.
    const int NL = prim ? 60 * NBel : 30 * NBel;
    const int NC = prim ? NL : 10 * static_cast<int>(bel.choice.size());
    const int K = m.candidate_sites;
    // A correlated importance (rho > 0): the candidates' importance depends on
    // the site left's, and so do the departure's values CL and LW, kept per
    // importance i0 of the site left (NI = 10).
    const double rho = m.candidate_importance_correlation;
    const int NI = rho > 0.0 ? 10 : 1;
    // The departure from the arrival values per type (K > 1 or rho > 0), not W.
    const bool typed = K > 1 || NI > 1;
    const int R = ring_slots(m, g);
    const std::size_t slot = static_cast<std::size_t>(g.nB) * NS * NL;
    const std::size_t per_slice = static_cast<std::size_t>(g.nB) * NS;
    const std::size_t row = static_cast<std::size_t>(NS) * NL;  // a battery cell's values in a slice

    Solution sol{};
    sol.actions = o.actions;
    sol.grid = SolverGrid{g.h, g.a, g.nT, g.nB, NS, NC};
    sol.model_fingerprint = m.params.fingerprint();
    sol.memory_bytes = bytes;
    sol.candidates = K;
    sol.importance_correlation = rho;
    sol.hidden = bel.hidden;
    sol.indication_accuracy = bel.hidden ? m.difficulty_indication_accuracy : 0.0;
    sol.belief_runs = bel.runs;
    sol.beliefs = NBel;
    // Not zeroed here: each cell zeroes and fills its own entries in the
    // parallel sweep (the in-window copies included), so every entry is
    // written before it is read.
    sol.policy.resize(static_cast<std::size_t>(g.nT) * per_slice * NC);
    advise_huge_pages(sol.policy.data(), sol.policy.size());
    sol.arrival_value.assign(static_cast<std::size_t>(g.nT) * per_slice, 0.0);
    // The last R slices of U, and the slice being computed (the last of the
    // R + 1 slots of one slab): a finished slice takes the place of the
    // slice that no successor reaches any more by a swap of pointers.
    std::vector<double, DefaultInitAllocator<double>> slab(static_cast<std::size_t>(R + 1) * slot);
    advise_huge_pages(slab.data(), slab.size() * sizeof(double));
    std::fill(slab.begin(), slab.end(), 0.0);
    std::vector<double *> ring(static_cast<std::size_t>(R));
    for (int r = 0; r < R; ++r) ring[static_cast<std::size_t>(r)] = slab.data() + static_cast<std::size_t>(r) * slot;
    double *scratch = slab.data() + static_cast<std::size_t>(R) * slot;
    std::vector<double> LW(prim ? 0 : static_cast<std::size_t>(g.nT) * per_slice * NI, 0.0);
    std::vector<double> W_new(per_slice), LW_new(prim ? 0 : per_slice * NI), CL(per_slice * NI);
    auto U = [&](int mcell) { return ring[static_cast<std::size_t>(mcell % R)]; };
    // A slice inside the solar window has the same values in every battery
    // cell (below): its slot holds only the top cell's, and readers take
    // that one for any battery cell, which is the same value.
    std::vector<char> uniform(static_cast<std::size_t>(R), 0);
    auto row_of = [&](int mcell, int jj) {
        const int jr = uniform[static_cast<std::size_t>(mcell % R)] ? g.nB - 1 : jj;
        return U(mcell) + static_cast<std::size_t>(jr) * row;
    };
    // K > 1 or rho > 0: the arrival value per type, kept for the slices a drive reaches.
    const std::size_t tslot = typed ? per_slice * kTypes : 0;
    std::vector<double> Aring(static_cast<std::size_t>(R) * tslot, 0.0), A_new(tslot, 0.0);
    if (typed) sol.type_value.assign(static_cast<std::size_t>(g.nT) * per_slice * kTypes, 0.0f);
    auto Aslice = [&](int mcell) { return Aring.data() + static_cast<std::size_t>(mcell % R) * tslot; };
    // The failed run's successor of local l (belief beta) in per-local values M:
    // the next belief, or at the cap the posterior's average of the known
    // difficulties (docs/solver.md, "Hidden difficulty").
    auto failed = [&](const double *M, int l, int beta) {
        const int to = bel.fail_to[static_cast<std::size_t>(beta)];
        if (to >= 0) return M[l + (to - beta) * 10];
        const auto &w = bel.cap[static_cast<std::size_t>(beta)];
        double v = 0.0;
        for (int d = 0; d < 3; ++d) {
            // A difficulty the runs have ruled out adds nothing (not 0 x -inf).
            const double wd = w[static_cast<std::size_t>(d)];
            if (wd != 0.0) v += wd * M[l + (bel.known(d) - beta) * 10];
        }
        return v;
    };
    double *const W = sol.arrival_value.data();

    // References, not structured bindings: C++17 lambdas cannot capture those.
    const std::array<ActionSpec, 4> specs = action_specs(m);
    const ActionSpec &leave = specs[0], &picture = specs[1], &spectro = specs[2], &wait = specs[3];
    const double q = m.picture_storage_probability;

    const unsigned threads = resolve_threads(o.threads);
    std::vector<std::array<Kernel, 4>> kernels(g.nB);

    // The parts of each local state l, looked up instead of divided in the
    // inner loops (the divisors depend on the belief states at run time).
    // Primitive: l = ((p * 2 + g) * NBel + beta) * 10 + i, pg = p * 2 + g;
    // macro: l = (p * NBel + beta) * 10 + i, pg = p. de: what the day's end
    // pays at the site (the action has no effect), as the backups compute it.
    const int B10 = 10 * NBel;
    std::vector<int> l_pg(static_cast<std::size_t>(NL)), l_beta(static_cast<std::size_t>(NL));
    std::vector<double> l_de(static_cast<std::size_t>(NL));
    for (int l = 0; l < NL; ++l) {
        const int i = l % 10, pg = l / B10;
        l_pg[static_cast<std::size_t>(l)] = pg;
        l_beta[static_cast<std::size_t>(l)] = (l / 10) % NBel;
        l_de[static_cast<std::size_t>(l)] = prim ? i * m.reward[pg / 2][pg % 2] : i * m.reward[pg][0];
    }
    // Where each local state's outcomes lead, in the same per-local values:
    // a picture that adds one (l_pic; primitive with p < 2, macro always),
    // a successful run (l_hit; primitive), a failed run (l_miss: the next
    // belief, or -1 at the cap, which averages the known difficulties). The
    // success probabilities as the backups use them: ps and 1 - ps.
    std::vector<int> l_pic(static_cast<std::size_t>(NL)), l_hit(static_cast<std::size_t>(NL)),
        l_miss(static_cast<std::size_t>(NL));
    std::vector<double> l_ps(static_cast<std::size_t>(NL)), l_pf(static_cast<std::size_t>(NL));
    for (int l = 0; l < NL; ++l) {
        const auto u = static_cast<std::size_t>(l);
        const int pg = l_pg[u], beta = l_beta[u];
        const bool got = prim && pg % 2 == 1;  // satisfactory data already: the run changes nothing
        const int p = prim ? pg / 2 : pg;
        l_pic[u] = prim ? l + (p < 2 ? 2 * B10 : 0) : l + B10;
        l_hit[u] = got ? l : l + B10;
        const int to = bel.fail_to[static_cast<std::size_t>(beta)];
        l_miss[u] = got ? l : (to >= 0 ? l + (to - beta) * 10 : -1);
        l_ps[u] = bel.success[static_cast<std::size_t>(beta)];
        l_pf[u] = 1.0 - l_ps[u];
    }

    // Started once: a slice's parallel work is short (about 2 ms at the default grid).
    ThreadTeam team(threads);
    for (int k = 0; k < g.nT; ++k) {
        double *Wk = W + static_cast<std::size_t>(k) * per_slice;
        double *LWk = prim ? nullptr : LW.data() + static_cast<std::size_t>(k) * per_slice * NI;
        // The block maximum over successor cells, for every storage level at
        // once: a battery cell's storage levels and local states are
        // contiguous in a slice. The first cell is copied, which is what the
        // maximum with -inf gives, bit for bit.
        auto block_max = [&](const Entry &e, double *out) {
            bool first = true;
            for (int mc = e.m_lo; mc <= e.m_hi; ++mc) {
                // In a window slice every battery cell is the top one: one row.
                const bool same = uniform[static_cast<std::size_t>(mc % R)] != 0;
                for (int jj = same ? e.j_hi(mc) : e.j_lo(mc); jj <= e.j_hi(mc); ++jj) {
                    const double *src = row_of(mc, jj);
                    if (first) {
                        std::copy(src, src + row, out);
                        first = false;
                    } else {
                        for (std::size_t x = 0; x < row; ++x) out[x] = std::max(out[x], src[x]);
                    }
                }
            }
            if (first) std::fill(out, out + row, kNegInf);
        };
        // The same over a per-cell table (W, or LW with ni values per cell), for storage s.
        auto table_max = [&](const double *table, const double *own_old, const Entry &e, int s, int ni = 1,
                             int i = 0) {
            double v = kNegInf;
            for (int mc = e.m_lo; mc <= e.m_hi; ++mc) {
                const double *tm = mc == k ? own_old : table + static_cast<std::size_t>(mc) * per_slice * ni;
                for (int jj = e.j_lo(mc); jj <= e.j_hi(mc); ++jj) {
                    v = std::max(v, tm[(static_cast<std::size_t>(jj) * NS + s) * ni + i]);
                }
            }
            return v;
        };

        {
            // Every successor lies in an earlier slice: the cells of this
            // slice are independent, so the order (and the thread count)
            // does not change any value.
            const std::vector<double> W_old(Wk, Wk + per_slice);
            std::vector<double> LW_old(prim ? 0 : per_slice * NI);
            if (!prim) std::copy(LWk, LWk + per_slice * NI, LW_old.begin());
            // Inside the solar window the battery does not matter: every
            // battery cell of the slice has the same kernel (always
            // affordable, battery full after the action) and so the same
            // values, bit for bit. The top cell is computed; the others'
            // tables (W, CL, LW, the policy) are copies of it, and U's slot
            // keeps the top row only (uniform, above).
            const bool in_window = g.lo(k) >= g.wl + g.eps && g.hi(k) <= g.wh - g.eps;
            const int first = in_window ? g.nB - 1 : 0;
            team.run(static_cast<std::uint64_t>(g.nB - first), [&](std::uint64_t jb) {
                const int j = first + static_cast<int>(jb);
                // The cell's kernels are built by the thread that uses them:
                // one parallel round per slice, and none for the battery
                // cells of a window slice, which are copies.
                kernels[j] = {build_kernel(g, k, j, leave, R), build_kernel(g, k, j, picture, R),
                              build_kernel(g, k, j, spectro, R), build_kernel(g, k, j, wait, R)};
                for (const Kernel &kn : kernels[j]) {
                    // check_options() refuses a time step longer than the shortest duration.
                    if (kn.self) fail(ROVER_E_INTERNAL, "an action ends in the time cell it started from");
                }
                const auto &KN = kernels[j];
                const Kernel &KL = KN[0], &KP = KN[1], &KS = KN[2], &KW = KN[3];
                std::vector<double> Ms(row), Qw(row), Qp(row), Qs(row);
                std::vector<Outcome> outcomes;
                for (int s = 0; s < NS; ++s) {
                    const std::size_t c = static_cast<std::size_t>(j) * NS + s;
                    if (!typed) {
                        double cl = 0.0;
                        for (const Entry &e : KL.entries) {
                            double v = e.m_hi < 0 ? 0.0 : table_max(W, W_old.data(), e, s);
                            if (e.end) v = std::max(v, 0.0);
                            cl += e.p * v;
                        }
                        CL[c] = cl;
                    } else {
                        // K iid candidates: the expected maximum over them of each
                        // one's bound, per piece and the type the rover sees.
                        outcomes.clear();
                        for (const Entry &e : KL.entries) {
                            std::array<double, kTypes> v;
                            v.fill(e.m_hi < 0 ? 0.0 : kNegInf);
                            for (int mc = e.m_lo; e.m_hi >= 0 && mc <= e.m_hi; ++mc) {
                                const double *am = Aslice(mc);
                                for (int jj = e.j_lo(mc); jj <= e.j_hi(mc); ++jj) {
                                    const double *src = am + (static_cast<std::size_t>(jj) * NS + s) * kTypes;
                                    for (int t = 0; t < kTypes; ++t) v[t] = std::max(v[t], src[t]);
                                }
                            }
                            if (e.end) {
                                for (double &x : v) x = std::max(x, 0.0);
                            }
                            if (!bel.hidden) {
                                for (int t = 0; t < kTypes; ++t) outcomes.push_back({v[t], e.p / kTypes, t % 10});
                            } else {
                                // The candidates' difficulties are not seen: the
                                // indication of the one chosen is uniform, whatever the choice.
                                for (int i = 0; i < 10; ++i) {
                                    outcomes.push_back({((v[i] + v[10 + i]) + v[20 + i]) / 3.0, e.p / 10.0, i});
                                }
                            }
                        }
                        std::sort(outcomes.begin(), outcomes.end());
                        for (int i0 = 0; i0 < NI; ++i0) {
                            CL[c * NI + i0] = expected_max(outcomes, K, rho, NI > 1 ? i0 : -1);
                        }
                    }
                    if (!prim) {
                        for (int i0 = 0; i0 < NI; ++i0) {
                            double lw = kNegInf;
                            if (KL.affordable) lw = CL[c * NI + i0];
                            if (KL.unaffordable) {
                                double wv = 0.0;
                                for (const Entry &e : KW.entries) {
                                    double v = e.m_hi < 0 ? 0.0 : table_max(LW.data(), LW_old.data(), e, s, NI, i0);
                                    if (e.end) v = std::max(v, 0.0);
                                    wv += e.p * v;
                                }
                                lw = std::max(lw, wv);
                            }
                            LW_new[c * NI + i0] = lw;
                        }
                    }
                }
                // Expected successor value of an action, for every storage
                // level: for each entry (in the kernel's order, so that every
                // sum adds in the same order), the block maximum of U at the
                // successor's storage and local state. combine(e, M, Q) adds
                // the entry's share; with e.end the day may end, where the
                // site pays de(l) (the action has no effect).
                auto accumulate = [&](const Kernel &K, auto &&combine, std::vector<double> &Q) {
                    std::fill(Q.begin(), Q.end(), 0.0);
                    for (const Entry &e : K.entries) {
                        if (e.m_hi < 0) std::fill(Ms.begin(), Ms.end(), kNegInf);
                        else block_max(e, Ms.data());
                        combine(e, Ms.data(), Q.data());
                    }
                };
                auto de = [&](int l) { return l_de[static_cast<std::size_t>(l)]; };
                auto X = [&](const Entry &e, int l, double v) { return e.end ? std::max(de(l), v) : v; };
                // The wait: the same local state (both action sets).
                accumulate(KW, [&](const Entry &e, const double *M, double *Q) {
                    for (std::size_t x = 0; x < row; ++x) Q[x] += e.p * X(e, static_cast<int>(x % NL), M[x]);
                }, Qw);
                // A picture from storage s > 0 fills a unit with probability q.
                const bool pictures = NS > 1 && KP.affordable;
                if (pictures) {
                    const int upto = prim ? NL : 2 * B10;  // macro: p < 2
                    accumulate(KP, [&](const Entry &e, const double *M, double *Q) {
                        for (int s = 1; s < NS; ++s) {
                            const double *Mc = M + static_cast<std::size_t>(s) * NL, *Mf = Mc - NL;
                            double *Qc = Q + static_cast<std::size_t>(s) * NL;
                            for (int l = 0; l < upto; ++l) {
                                const int lp = l_pic[static_cast<std::size_t>(l)];
                                Qc[l] += e.p * ((1.0 - q) * X(e, l, Mc[lp]) + q * X(e, l, Mf[lp]));
                            }
                        }
                    }, Qp);
                }
                if (KS.affordable) {
                    accumulate(KS, [&](const Entry &e, const double *M, double *Q) {
                        for (int s = 0; s < NS; ++s) {
                            const double *Mc = M + static_cast<std::size_t>(s) * NL;
                            double *Qc = Q + static_cast<std::size_t>(s) * NL;
                            // The leave mode after satisfactory data (macro), per importance of the site (rho > 0).
                            std::array<double, 10> lw{};
                            if (!prim) {
                                for (int i0 = 0; i0 < NI; ++i0) {
                                    lw[static_cast<std::size_t>(i0)] =
                                        e.m_hi < 0 ? kNegInf : table_max(LW.data(), LW_old.data(), e, s, NI, i0);
                                }
                            }
                            for (int l = 0; l < NL; ++l) {
                                const auto u = static_cast<std::size_t>(l);
                                const int miss = l_miss[u];
                                // With satisfactory data the belief no longer matters.
                                const double fv = miss >= 0 ? Mc[miss] : failed(Mc, l, l_beta[u]);
                                const double hit =
                                    prim ? Mc[l_hit[u]]
                                         : (l % 10) * m.reward[l_pg[u]][1] + lw[static_cast<std::size_t>(NI > 1 ? l % 10 : 0)];
                                Qc[l] += e.p * (l_ps[u] * X(e, l, hit) + l_pf[u] * X(e, l, fv));
                            }
                        }
                    }, Qs);
                }
                double *out = scratch + static_cast<std::size_t>(j) * NS * NL;
                std::uint8_t *pol = sol.policy.data() + (static_cast<std::size_t>(k) * per_slice +
                                                         static_cast<std::size_t>(j) * NS) * NC;
                std::fill(pol, pol + static_cast<std::size_t>(NS) * NC, std::uint8_t{0});
                for (int s = 0; s < NS; ++s) {
                    const std::size_t c = static_cast<std::size_t>(j) * NS + s;
                    const double *Qw_s = Qw.data() + static_cast<std::size_t>(s) * NL;
                    const double *Qp_s = Qp.data() + static_cast<std::size_t>(s) * NL;
                    const double *Qs_s = Qs.data() + static_cast<std::size_t>(s) * NL;
                    if (prim) {
                        for (int l = 0; l < NL; ++l) {
                            double best = kNegInf;
                            int arg = 0;
                            auto offer = [&](double v, Action a) {
                                if (v > best) {
                                    best = v;
                                    arg = static_cast<int>(a);
                                }
                            };
                            double vl = kNegInf;
                            if (KL.affordable) vl = de(l) + CL[c * NI + (NI > 1 ? l % 10 : 0)];
                            if (KL.unaffordable) vl = std::max(vl, Qw_s[l]);
                            offer(vl, Action::leave);
                            double vp = kNegInf;
                            if (s > 0 && KP.affordable) vp = Qp_s[l];
                            if (s == 0 || KP.unaffordable) vp = std::max(vp, Qw_s[l]);
                            offer(vp, Action::picture);
                            double vs = kNegInf;
                            if (KS.affordable) vs = Qs_s[l];
                            if (KS.unaffordable) vs = std::max(vs, Qw_s[l]);
                            offer(vs, Action::spectrometer);
                            offer(Qw_s[l], Action::wait);
                            out[static_cast<std::size_t>(s) * NL + l] = best;
                            pol[static_cast<std::size_t>(s) * NC + l] = static_cast<std::uint8_t>(arg);
                        }
                        double w = 0.0;
                        for (int a = 0; a < 3; ++a) {
                            for (int i = 0; i < 10; ++i) {
                                const double v = out[static_cast<std::size_t>(s) * NL + bel.arrival[a] * 10 + i];
                                w += v;
                                if (typed) A_new[c * kTypes + a * 10 + i] = v;
                            }
                        }
                        W_new[c] = w / 30.0;
                    } else {
                        // Investigating states (p, d, i) with g = no; l = (p * 3 + d) * 10 + i.
                        for (int l = 0; l < NL; ++l) {
                            const int p = l_pg[static_cast<std::size_t>(l)];
                            double v = kNegInf;
                            if (p < 2 && s > 0) {
                                if (KP.affordable) v = Qp_s[l];
                                if (KP.unaffordable) v = std::max(v, Qw_s[l]);
                            } else {
                                if (KS.affordable) v = Qs_s[l];
                                if (KS.unaffordable) v = std::max(v, Qw_s[l]);
                            }
                            out[static_cast<std::size_t>(s) * NL + l] = v;
                        }
                        // Arrival choices: on arrival (the first 3 belief states of
                        // bel.choice, whose values make W) and, hidden, with the
                        // difficulty known (the start site).
                        double w = 0.0;
                        for (int a = 0; a < static_cast<int>(bel.choice.size()); ++a) {
                            for (int i = 0; i < 10; ++i) {
                                const int l = bel.choice[static_cast<std::size_t>(a)] * 10 + i;
                                const double left = i * m.reward[0][0] + LW_new[c * NI + (NI > 1 ? i : 0)];
                                const double inv = out[static_cast<std::size_t>(s) * NL + l];
                                const bool investigate = inv > left;
                                pol[static_cast<std::size_t>(s) * NC + a * 10 + i] =
                                    static_cast<std::uint8_t>(investigate ? Choice::investigate : Choice::leave);
                                if (a < 3) {
                                    const double v = investigate ? inv : left;
                                    w += v;
                                    if (typed) A_new[c * kTypes + a * 10 + i] = v;
                                }
                            }
                        }
                        W_new[c] = w / 30.0;
                    }
                }
            });
            for (int j = 0; j < first; ++j) {
                const std::size_t top = static_cast<std::size_t>(g.nB - 1);
                std::copy_n(W_new.begin() + static_cast<std::ptrdiff_t>(top * NS), NS,
                            W_new.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(j) * NS));
                std::copy_n(CL.begin() + static_cast<std::ptrdiff_t>(top * NS * NI), NS * NI,
                            CL.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(j) * NS * NI));
                if (!prim) {
                    std::copy_n(LW_new.begin() + static_cast<std::ptrdiff_t>(top * NS * NI), NS * NI,
                                LW_new.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(j) * NS * NI));
                }
                if (typed) {
                    std::copy_n(A_new.begin() + static_cast<std::ptrdiff_t>(top * NS * kTypes), NS * kTypes,
                                A_new.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(j) * NS * kTypes));
                }
                std::uint8_t *pol = sol.policy.data() + static_cast<std::size_t>(k) * per_slice * NC;
                std::copy_n(pol + top * NS * NC, NS * NC, pol + static_cast<std::size_t>(j) * NS * NC);
            }
            std::swap(ring[static_cast<std::size_t>(k % R)], scratch);
            uniform[static_cast<std::size_t>(k % R)] = in_window ? 1 : 0;
            std::copy(W_new.begin(), W_new.end(), Wk);
            if (!prim) std::copy(LW_new.begin(), LW_new.end(), LWk);
            if (typed) {
                std::copy(A_new.begin(), A_new.end(), Aslice(k));
                const auto at = static_cast<std::ptrdiff_t>(static_cast<std::size_t>(k) * tslot);
                std::transform(A_new.begin(), A_new.end(), sol.type_value.begin() + at,
                               [](double v) { return static_cast<float>(v); });
            }
        }
        if (o.progress && !o.progress(static_cast<double>(k + 1) / g.nT)) {
            fail(ROVER_E_CANCELLED, "the solve was cancelled by the progress callback");
        }
    }

    // The start state: T = L (the last time cell), the initial battery, full storage.
    const int k0 = g.nT - 1, j0 = sol.grid.battery_cell(m.battery_initial), s0 = m.storage_capacity;
    const std::size_t c0 = static_cast<std::size_t>(j0) * NS + s0;
    const int b0 = bel.start, i0 = m.start_importance;
    if (prim) {
        sol.upper = row_of(k0, j0)[static_cast<std::size_t>(s0) * NL +
                                   static_cast<std::size_t>(primitive_local(0, 0, b0, i0, NBel))];
    } else {
        const double left =
            i0 * m.reward[0][0] + LW[(static_cast<std::size_t>(k0) * per_slice + c0) * NI + (NI > 1 ? i0 : 0)];
        const double inv = row_of(k0, j0)[static_cast<std::size_t>(s0) * NL + static_cast<std::size_t>(b0 * 10 + i0)];
        sol.upper = std::max(left, inv);
    }
    return sol;
}

void check_export(const Model &m, const SolverOptions &o, std::uint64_t max_states) {
    if (o.actions != ActionSet::primitive) {
        fail(ROVER_E_INVALID_ARGUMENT, "the export covers the primitive action set only");
    }
    if (m.candidate_sites != 1 || m.hidden_difficulty != 0 || m.candidate_importance_correlation != 0.0) {
        fail(ROVER_E_INVALID_ARGUMENT,
             "the export covers the base model only (candidate_sites = 1, candidate_importance_correlation = 0, "
             "hidden_difficulty = 0)");
    }
    check_options(m, o);
    const Geometry g = geometry(m, o);
    const std::uint64_t nx = static_cast<std::uint64_t>(g.nT) * g.nB * (m.storage_capacity + 1) * kPrimitiveLocals;
    if (nx > max_states) {
        fail(ROVER_E_LIMIT, "the export of this grid has " + std::to_string(nx) + " cell states, more than " +
                                std::to_string(max_states) + ": export a coarser grid");
    }
}

namespace {

// Calls tr(from, action, to, p, r) for every transition of the export, in
// the file's order, and returns the number of states (choice nodes included).
template <class Transition>
std::uint64_t export_transitions(const Model &m, const Geometry &g, Transition &&tr) {
    const int NS = m.storage_capacity + 1, NL = kPrimitiveLocals;
    const std::uint64_t cells = static_cast<std::uint64_t>(g.nT) * g.nB * NS;
    const std::uint64_t nx = cells * NL;
    const int R = ring_slots(m, g);
    const std::array<ActionSpec, 4> specs = action_specs(m);
    const ActionSpec &leave = specs[0], &picture = specs[1], &spectro = specs[2], &wait = specs[3];
    const double q = m.picture_storage_probability;
    auto X = [&](int k, int j, int s, int l) {
        return 1 + ((static_cast<std::uint64_t>(k) * g.nB + j) * NS + s) * NL + static_cast<std::uint64_t>(l);
    };
    auto A = [&](int k, int j, int s) { return 1 + nx + (static_cast<std::uint64_t>(k) * g.nB + j) * NS + s; };
    std::uint64_t next = 1 + nx + cells;  // choice nodes are numbered from here
    // A choice node: the block maximum (and the day's end) as the agent's choice.
    auto choice = [&](const Entry &e, int s2, int l2, bool arrival, double end_reward) {
        const std::uint64_t y = next++;
        int a = 0;
        if (e.end || e.m_hi < 0) tr(y, a++, 0, 1.0, end_reward);
        if (e.m_hi >= 0) {
            for (int mc = e.m_lo; mc <= e.m_hi; ++mc) {
                for (int jj = e.j_lo(mc); jj <= e.j_hi(mc); ++jj) tr(y, a++, arrival ? A(mc, jj, s2) : X(mc, jj, s2, l2), 1.0, 0.0);
            }
        }
        return y;
    };
    for (int k = 0; k < g.nT; ++k) {
        for (int j = 0; j < g.nB; ++j) {
            const Kernel KL = build_kernel(g, k, j, leave, R), KP = build_kernel(g, k, j, picture, R),
                         KS = build_kernel(g, k, j, spectro, R), KW = build_kernel(g, k, j, wait, R);
            for (int s = 0; s < NS; ++s) {
                for (int l = 0; l < 30; ++l) tr(A(k, j, s), 0, X(k, j, s, l), 1.0 / 30.0, 0.0);
                for (int l = 0; l < NL; ++l) {
                    const int i = l % 10, pg = l / 30, d = (l / 10) % 3, p = l / 60, g1 = (l / 30) % 2;
                    const double de = i * m.reward[pg / 2][pg % 2];
                    const std::uint64_t x = X(k, j, s, l);
                    int a = 0;
                    auto waits = [&] {
                        const int act = a++;
                        for (const Entry &e : KW.entries) tr(x, act, choice(e, s, l, false, de), e.p, 0.0);
                    };
                    if (KL.affordable) {
                        const int act = a++;
                        for (const Entry &e : KL.entries) tr(x, act, choice(e, s, 0, true, 0.0), e.p, de);
                    }
                    if (KL.unaffordable) waits();
                    if (s > 0 && KP.affordable) {
                        const int act = a++;
                        const int lp = l + (p < 2 ? 60 : 0);
                        for (const Entry &e : KP.entries) {
                            tr(x, act, choice(e, s, lp, false, de), e.p * (1.0 - q), 0.0);
                            tr(x, act, choice(e, s - 1, lp, false, de), e.p * q, 0.0);
                        }
                    }
                    if (s == 0 || KP.unaffordable) waits();
                    if (KS.affordable) {
                        const int act = a++;
                        const double ps = m.spectrometer_success[d];
                        for (const Entry &e : KS.entries) {
                            tr(x, act, choice(e, s, g1 ? l : l + 30, false, de), e.p * ps, 0.0);
                            tr(x, act, choice(e, s, l, false, de), e.p * (1.0 - ps), 0.0);
                        }
                    }
                    if (KS.unaffordable) waits();
                    waits();
                }
            }
        }
    }
    return next;
}

}  // namespace

void export_mdp(const Model &m, const SolverOptions &o, std::uint64_t max_states, const ExportSink &out) {
    check_export(m, o, max_states);
    const Geometry g = geometry(m, o);
    const int NS = m.storage_capacity + 1;
    const std::uint64_t cells = static_cast<std::uint64_t>(g.nT) * g.nB * NS;
    // First pass: the number of states, and every value checked before a byte is written.
    const std::uint64_t states = export_transitions(m, g, [](std::uint64_t, int, std::uint64_t, double p, double r) {
        if (!std::isfinite(p) || !std::isfinite(r)) fail(ROVER_E_INTERNAL, "the export holds a non-finite transition");
    });
    const int j0 = std::clamp(static_cast<int>(std::floor(m.battery_initial / g.a)), 0, g.nB - 1);
    const std::uint64_t start = 1 + ((static_cast<std::uint64_t>(g.nT - 1) * g.nB + j0) * NS + m.storage_capacity) *
                                        kPrimitiveLocals +
                                static_cast<std::uint64_t>(primitive_local(0, 0, m.start_difficulty, m.start_importance));
    char line[160];
    auto put = [&](int n) {
        if (n < 0 || static_cast<std::size_t>(n) >= sizeof line) fail(ROVER_E_INTERNAL, "an export line does not fit");
        out(line, static_cast<std::size_t>(n));
    };
    put(std::snprintf(line, sizeof line,
                      "# rover-mdp optimistic MDP of the primitive action set (docs/solver.md, \"The exported MDP\")\n"));
    put(std::snprintf(line, sizeof line, "format rover-mdp/optimistic-mdp 1\n"));
    put(std::snprintf(line, sizeof line, "grid %.17g %.17g %d %d %d\n", g.h, g.a, g.nT, g.nB, NS));
    put(std::snprintf(line, sizeof line, "states %llu\nterminal 0\nstart %llu\narrivals %llu %llu\n",
                      static_cast<unsigned long long>(states), static_cast<unsigned long long>(start),
                      static_cast<unsigned long long>(1 + cells * kPrimitiveLocals), static_cast<unsigned long long>(cells)));
    export_transitions(m, g, [&](std::uint64_t from, int action, std::uint64_t to, double p, double r) {
        put(std::snprintf(line, sizeof line, "T %llu %d %llu %.17g %.17g\n", static_cast<unsigned long long>(from), action,
                          static_cast<unsigned long long>(to), p, r));
    });
}

}  // namespace rover
