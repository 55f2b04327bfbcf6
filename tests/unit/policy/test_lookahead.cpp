// Unit tests of the lookahead policy's parts (policy/lookahead.hpp) and of
// its value pass (solver/approx_values.hpp), on the core directly.
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>


#include "eval/evaluate.hpp"
#include "policy/lookahead.hpp"
#include "solver/approx_values.hpp"
#include "solver/solver.hpp"
#include "util/error.hpp"

#include "../unit.hpp"

using namespace rover;

namespace {

ModelPtr model_with(std::initializer_list<std::pair<const char *, double>> changes) {
    Params p;
    for (const auto &c : changes) p.set(param_index(c.first), c.second);
    return make_model(p);
}

// A simulator put in a chosen state.
Simulator at(const ModelPtr &m, double t, double b, int storage) {
    Simulator sim(m, 1);
    Snapshot x = sim.snapshot();
    x.state.time = t;
    x.state.battery = b;
    x.state.storage = storage;
    x.state.start_site = false;
    sim.restore(x);
    return sim;
}

// battery_after is the simulator's update, to the bit, across the window's
// edges, the day's end and the clamps (fixed durations make tau known).
void test_battery_matches_simulator(void **) {
    const ModelPtr m = model_with({{"picture_time_min", 0.2},
                                   {"picture_time_max", 0.2},
                                   {"spectrometer_time_min", 0.15},
                                   {"spectrometer_time_max", 0.15},
                                   {"traverse_time_min", 0.17},
                                   {"traverse_time_max", 0.17}});
    const double times[] = {12.0, 8.1, 8.05, 8.0, 7.9, 4.1, 4.05, 4.0, 3.95, 2.0, 0.16, 0.1};
    const double batteries[] = {10.0, 9.0, 2.6, 0.3, 0.05};
    int checked = 0;
    for (double t : times) {
        for (double b : batteries) {
            const struct {
                Action a;
                ActionShape shape;
                double tau;
            } cases[] = {{Action::picture, picture_shape(*m), 0.2},
                         {Action::spectrometer, spectrometer_shape(*m), 0.15},
                         {Action::leave, drive_shape(*m), 0.17},
                         {Action::wait, wait_shape(*m), m->wait_time}};
            for (const auto &c : cases) {
                Simulator sim = at(m, t, b, 3);
                if (!sim.affordable(c.shape.largest_energy)) continue;
                sim.step(c.a);
                assert_true(sim.state().battery == battery_after(*m, c.shape, t, b, c.tau));
                ++checked;
            }
        }
    }
    assert_true(checked > 100);
}

// A bilinear interpolant of pseudo-random node values, and the fine
// midpoint rule of its expectation over an action from (t0, b0).
struct Field {
    ApproxGrid g;
    std::vector<double> v;
    double operator()(double t, double b) const {
        const NodeWeights w = node_weights(g, t, b);
        auto at = [&](int k, int j) { return v[static_cast<std::size_t>(k) * g.battery_nodes + j]; };
        return (1 - w.ft) * ((1 - w.fb) * at(w.k, w.j) + w.fb * at(w.k, w.j + 1)) +
               w.ft * ((1 - w.fb) * at(w.k + 1, w.j) + w.fb * at(w.k + 1, w.j + 1));
    }
};

Field field(const Model &m, double h, double a) {
    Field f;
    f.g = ApproxGrid{h, a, static_cast<int>(std::lround(m.day_length / h)) + 1,
                     static_cast<int>(std::lround(m.battery_capacity / a)) + 1, 1, 1};
    std::uint64_t x = 12345;
    f.v.resize(static_cast<std::size_t>(f.g.time_nodes) * f.g.battery_nodes);
    for (double &e : f.v) {
        x = x * 6364136223846793005ull + 1442695040888963407ull;
        e = static_cast<double>(x >> 11) * 0x1.0p-53 * 10.0;
    }
    return f;
}

double midpoint(const Model &m, const Field &f, const ActionShape &a, double t0, double b0, double end_value) {
    // Split at the day's end, where the integrand jumps to end_value.
    const int n = 400000;
    const double lo = a.time_min, hi = std::min(a.time_min + a.time_span, t0);
    double sum = 0.0;
    if (hi > lo) {
        for (int i = 0; i < n; ++i) {
            const double tau = lo + (hi - lo) * (i + 0.5) / n;
            sum += f(t0 - tau, battery_after(m, a, t0, b0, tau));
        }
        sum *= (hi - lo) / n / a.time_span;
    }
    return sum + end_value * (1.0 - std::max(0.0, hi - lo) / a.time_span);
}

// The expectation is exact for the interpolant (to the midpoint rule's
// own error) wherever the successor path is straight, the weights and the
// day's end add up to 1, and the day's end has the duration's probability.
void test_expectation_exact(void **) {
    const ModelPtr mp = make_model(Params());
    const Model &m = *mp;
    const Field f = field(m, 0.02, 0.05);
    const ActionShape shapes[] = {picture_shape(m), spectrometer_shape(m), drive_shape(m)};
    // Before, inside and after the window, into it, and near the day's end.
    const double starts[][2] = {{11.3, 6.0}, {8.07, 5.5}, {6.0, 3.0}, {3.0, 4.47}, {0.2, 2.9}, {0.13, 9.0}};
    for (const ActionShape &a : shapes) {
        for (const auto &st : starts) {
            const double t0 = st[0], b0 = st[1];
            double weights = 0.0;
            double e = 0.0;
            const double end = expect_action(m, f.g, a, t0, b0, [&](double t1, double b1, double w) {
                weights += w;
                e += w * f(t1, b1);
            });
            assert_true(std::fabs(weights + end - 1.0) < 1e-12);
            const double lo = a.time_min, hi = a.time_min + a.time_span;
            const double want_end = t0 >= hi ? 0.0 : t0 <= lo ? 1.0 : (hi - t0) / a.time_span;
            assert_true(std::fabs(end - want_end) < 1e-12);
            const double ref = midpoint(m, f, a, t0, b0, 7.0);
            if (std::fabs(e + 7.0 * end - ref) > 1e-6) {
                print_error("t0 %g b0 %g span %g: %.12f != %.12f\n", t0, b0, a.time_span, e + 7.0 * end, ref);
                fail();
            }
        }
    }
}

// The pass: bit-identical for any thread count, the day's end at node 0,
// and its steps rounded to divide the day and the capacity.
void test_pass(void **) {
    const ModelPtr m = make_model(Params());
    for (ActionSet as : {ActionSet::macro, ActionSet::primitive}) {
        ApproxOptions o;
        o.actions = as;
        o.time_step = 0.1;
        o.battery_step = 0.5;
        o.threads = 1;
        const ApproxValuesPtr one = approx_values(m, o);
        o.threads = 3;
        const ApproxValuesPtr three = approx_values(m, o);
        assert_true(one->values.size() == three->values.size());
        assert_true(std::memcmp(one->values.data(), three->values.data(), one->values.size() * sizeof(float)) == 0);
        assert_int_equal(one->grid.time_nodes, 121);
        assert_int_equal(one->grid.battery_nodes, 21);
        const int arrival = as == ActionSet::macro ? kMacroArrival : kPrimitiveArrival;
        assert_true(one->at(0, 3, 2, arrival) == 0.0f);       // f(0, 0) = 0 pays nothing
        assert_true(one->at(120, 0, 4, arrival) > 100.0f);   // a whole day ahead
    }
    ApproxOptions o;
    o.actions = ActionSet::macro;
    o.time_step = 0.03;
    o.battery_step = 0.3;
    const ApproxGrid g = approx_grid(*m, o);
    assert_true(g.time_nodes == 401 && std::fabs(g.time_step - 0.03) < 1e-15);
    assert_true(g.battery_nodes == 34 && std::fabs(g.battery_step - 10.0 / 33.0) < 1e-15);
    o.time_step = 0.2;  // longer than the spectrometer's 0.107 h
    bool refused = false;
    try {
        approx_grid(*m, o);
    } catch (const Error &e) {
        refused = e.status() == ROVER_E_INVALID_ARGUMENT && std::strstr(e.what(), "shortest") != nullptr;
    }
    assert_true(refused);
}

// What the lookahead covers, and what it names when it does not.
void test_covers(void **) {
    std::string why;
    assert_true(lookahead_covers(*make_model(Params()), ActionSet::macro, &why));
    assert_false(lookahead_covers(*model_with({{"candidate_sites", 2}}), ActionSet::primitive, &why));
    assert_true(why.find("candidate_sites") != std::string::npos);
    assert_false(lookahead_covers(*model_with({{"hidden_difficulty", 1}}), ActionSet::macro, &why));
    assert_false(lookahead_covers(*model_with({{"candidate_importance_correlation", 0.5}}), ActionSet::macro, &why));
    const ModelPtr runs = model_with({{"investigate_max_spectrometer_runs", 2}});
    assert_false(lookahead_covers(*runs, ActionSet::macro, &why));
    assert_true(lookahead_covers(*runs, ActionSet::primitive, &why));
}

// At a node the policy's backup is the pass's: its best Q is the table's value there.
void test_policy_is_the_pass_at_nodes(void **) {
    const ModelPtr m = make_model(Params());
    for (ActionSet as : {ActionSet::macro, ActionSet::primitive}) {
        ApproxOptions o;
        o.actions = as;
        o.time_step = 0.1;
        o.battery_step = 0.5;
        const ApproxValuesPtr t = approx_values(m, o);
        const LookaheadPolicy pol{t};
        int checked = 0;
        for (int k : {3, 17, 30, 64, 100, 119}) {
            for (int j : {0, 5, 13, 20}) {
                for (int s : {0, 2, 4}) {
                    State st{};
                    st.time = k * t->grid.time_step;
                    st.battery = j * t->grid.battery_step;
                    st.storage = s;
                    st.at_site = true;
                    double w = 0.0;
                    for (int d = 0; d < 3; ++d) {
                        for (int i = 0; i < 10; ++i) {
                            st.difficulty = st.site_difficulty = d;
                            st.importance = i;
                            double best;
                            if (as == ActionSet::macro) {
                                double q[2];
                                pol.macro_q(st, q);
                                best = std::max(q[0], q[1]);
                            } else {
                                double q[4];
                                pol.primitive_q(st, q);
                                best = std::max(std::max(q[0], q[1]), std::max(q[2], q[3]));
                                const float v = t->at(k, j, s, primitive_local(0, 0, d, i));
                                assert_true(std::fabs(best - v) <= 1e-5 * (1.0 + std::fabs(v)));
                            }
                            w += best;
                        }
                    }
                    const float want = t->at(k, j, s, as == ActionSet::macro ? kMacroArrival : kPrimitiveArrival);
                    assert_true(std::fabs(w / 30.0 - want) <= 1e-5 * (1.0 + std::fabs(want)));
                    ++checked;
                }
            }
        }
        assert_int_equal(checked, 72);
    }
}

// On a coarse grid the lookahead beats the cell's stored choice by more
// than three standard errors of the paired difference.
void test_beats_stored_choice(void **) {
    const ModelPtr m = make_model(Params());
    for (ActionSet as : {ActionSet::macro, ActionSet::primitive}) {
        SolverOptions so;
        so.actions = as;
        so.time_step = 0.1;
        so.battery_step = 0.5;
        so.threads = 2;
        auto sol = std::make_shared<const Solution>(solve(*m, so));
        ApproxOptions o;
        o.actions = as;
        o.time_step = 0.1;
        o.battery_step = 0.5;
        o.threads = 2;
        SolverPolicy la{sol};
        la.lookahead = std::make_shared<const LookaheadPolicy>(LookaheadPolicy{approx_values(m, o)});
        const PairedSummary r = evaluate_paired(m, Policy{la}, Policy{SolverPolicy{sol}}, 20000, 77, 2);
        print_message("%s: lookahead %.3f, stored choice %.3f, difference %.3f (se %.3f)\n",
                      as == ActionSet::macro ? "macro" : "primitive", r.a.mean, r.b.mean, r.difference.mean,
                      r.difference.se);
        assert_true(r.difference.mean > 3.0 * r.difference.se);
    }
}

}  // namespace

int main() {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_battery_matches_simulator), cmocka_unit_test(test_expectation_exact),
        cmocka_unit_test(test_pass),
        cmocka_unit_test(test_covers),
        cmocka_unit_test(test_policy_is_the_pass_at_nodes),
        cmocka_unit_test(test_beats_stored_choice),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
