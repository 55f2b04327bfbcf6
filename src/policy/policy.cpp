#include "policy/policy.hpp"

#include <algorithm>
#include <string>

#include "util/error.hpp"

namespace rover {

void observe(const State &s, double *out) {
    out[ROVER_OBS_TIME] = s.time;
    out[ROVER_OBS_BATTERY] = s.battery;
    out[ROVER_OBS_STORAGE] = s.storage;
    out[ROVER_OBS_DIFFICULTY] = s.difficulty;
    out[ROVER_OBS_IMPORTANCE] = s.importance;
    out[ROVER_OBS_PICTURES] = s.pictures;
    out[ROVER_OBS_SPECTROMETER] = s.spectrometer ? 1.0 : 0.0;
}

Choice CallbackPolicy::choose(const State &s) const {
    double obs[ROVER_OBS_SIZE];
    observe(s, obs);
    int c = fn(obs, ROVER_OBS_SIZE, abstraction.index(s), user_data);
    if (c != ROVER_CHOICE_INVESTIGATE && c != ROVER_CHOICE_LEAVE) {
        fail(ROVER_E_CALLBACK, "the policy callback returned " + std::to_string(c) +
                                   ", which is neither ROVER_CHOICE_LEAVE (0) nor ROVER_CHOICE_INVESTIGATE (1)");
    }
    return static_cast<Choice>(c);
}

namespace {

std::size_t solver_cell(const SolverGrid &g, const State &s) { return g.cell(s.time, s.battery, s.storage); }

}  // namespace

Choice SolverPolicy::choose(const State &s) const {
    if (lookahead) return lookahead->choose(s);
    if (primitive()) {
        fail(ROVER_E_INVALID_ARGUMENT,
             "a primitive-action solver policy chooses primitive actions, not leave/investigate (use rover_policy_act)");
    }
    const Solution &sol = *solution;
    const SolverGrid &g = sol.grid;
    // Hidden difficulty: the choice on arrival (indication a = 0..2) or at
    // the start site, whose difficulty is known (a = 3 + d).
    const int a = sol.hidden && s.start_site ? 3 + s.difficulty : s.difficulty;
    const std::size_t l = static_cast<std::size_t>(a * 10 + s.importance);
    return static_cast<Choice>(sol.policy[solver_cell(g, s) * g.locals + l]);
}

Action SolverPolicy::act(const State &s) const {
    if (lookahead) return lookahead->act(s);
    if (!primitive()) {
        // The macro's choice, turned into the primitive action the simulator's decide() would start with.
        if (choose(s) == Choice::leave) return Action::leave;
        if (s.pictures < 2 && s.storage > 0) return Action::picture;
        return s.spectrometer ? Action::leave : Action::spectrometer;
    }
    const Solution &sol = *solution;
    const SolverGrid &g = sol.grid;
    const int beta = sol.belief_index(s.difficulty, s.failed_runs, s.start_site);
    return static_cast<Action>(sol.policy[solver_cell(g, s) * g.locals +
                                          static_cast<std::size_t>(primitive_local(
                                              s.pictures, s.spectrometer ? 1 : 0, beta, s.importance, sol.beliefs))]);
}

int SolverPolicy::candidate(const Simulator &sim) const {
    const Solution &sol = *solution;
    const SolverGrid &g = sol.grid;
    // Each candidate's drive made on a copy (the simulator's own stream is
    // not touched): the bound on the arrival value there, 0 if the day ends.
    auto value = [&](int c) {
        Simulator trial = sim;
        trial.drive_to(c);
        if (trial.done()) return 0.0;
        const State &t = trial.state();
        const float *v = sol.type_value.data() + solver_cell(g, t) * 30;
        const int i = sim.candidate(c).importance;
        if (!sol.hidden) return static_cast<double>(v[sim.candidate(c).difficulty * 10 + i]);
        return (static_cast<double>(v[i]) + v[10 + i] + v[20 + i]) / 3.0;
    };
    int best = sim.default_candidate();
    double best_value = value(best);
    for (int c = 0; c < sim.candidate_count(); ++c) {
        if (c == best) continue;
        const double v = value(c);
        if (v > best_value) {
            best_value = v;
            best = c;
        }
    }
    return best;
}

Choice PrimitiveTabularPolicy::choose(const State &) const {
    fail(ROVER_E_INVALID_ARGUMENT,
         "a primitive-action learner's policy chooses primitive actions, not leave/investigate (use rover_policy_act)");
}

const Abstraction *policy_abstraction(const Policy &p) {
    if (auto *t = std::get_if<TabularPolicy>(&p)) return &t->abstraction;
    if (auto *t = std::get_if<PrimitiveTabularPolicy>(&p)) return &t->abstraction;
    if (auto *c = std::get_if<CallbackPolicy>(&p)) return &c->abstraction;
    return nullptr;
}

std::vector<int> policy_thresholds(const Policy &p) {
    if (auto *t = std::get_if<ThresholdPolicy>(&p)) return {t->threshold};
    auto *tab = std::get_if<TabularPolicy>(&p);
    if (std::holds_alternative<PrimitiveTabularPolicy>(p)) {
        fail(ROVER_E_INVALID_ARGUMENT, "a primitive-action policy has no per-time-bin investigate thresholds");
    }
    if (std::holds_alternative<SolverPolicy>(p)) {
        fail(ROVER_E_INVALID_ARGUMENT, "a solver policy decides from the full state: it has no per-time-bin thresholds");
    }
    if (!tab) fail(ROVER_E_INVALID_ARGUMENT, "a callback policy has no table to read thresholds from");
    const Abstraction &a = tab->abstraction;
    std::vector<int> out(a.time_bins, 10);
    for (std::uint32_t t = 0; t < a.time_bins; ++t) {
        std::size_t base = t * a.per_time_bin();
        for (int i = 0; i < 10; ++i) {
            if (tab->table[base + static_cast<std::size_t>(i)] == static_cast<std::uint8_t>(Choice::investigate)) {
                out[t] = i;
                break;
            }
        }
    }
    return out;
}

}  // namespace rover
