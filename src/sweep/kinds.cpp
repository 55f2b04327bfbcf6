// The policy kinds of a sweep file: threshold, file, learn, solve
// (docs/sweep.md, "Policy specs").
#include "kinds.hpp"

#include <algorithm>
#include <vector>

#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/learners.h"
#include "rover-mdp/solver.h"

#include "parse.hpp"

namespace rover_sweep {

using namespace parse;

namespace {

void check(int rc, const std::string &what) {
    if (rc != ROVER_OK) throw SweepError(what + ": " + rover_last_error());
}

struct AbstractionDeleter {
    void operator()(rover_abstraction *p) const { rover_abstraction_destroy(p); }
};
struct LearnerDeleter {
    void operator()(rover_learner *p) const { rover_learner_destroy(p); }
};
struct SolverDeleter {
    void operator()(rover_solver *p) const { rover_solver_destroy(p); }
};
using Abstraction = std::unique_ptr<rover_abstraction, AbstractionDeleter>;
using Learner = std::unique_ptr<rover_learner, LearnerDeleter>;
using Solver = std::unique_ptr<rover_solver, SolverDeleter>;

bool is_threshold_spec(const std::string &s) { return s.compare(0, 10, "threshold:") == 0; }

int threshold_of(const std::string &s, const std::string &pointer) {
    const std::string k = s.substr(10);
    if (k.empty() || k.size() > 2 || k.find_first_not_of("0123456789") != std::string::npos || std::stoi(k) > 10) {
        fail_here(pointer, "expected threshold:K with K in 0..10, got '" + s + "'");
    }
    return std::stoi(k);
}

std::string one_of(const json &v, const std::string &pointer, const char *what, const std::vector<std::string> &names) {
    std::string known;
    for (const std::string &n : names) known += (known.empty() ? "" : ", ") + n;
    if (!v.is_string() || std::find(names.begin(), names.end(), v.get<std::string>()) == names.end()) {
        fail_here(pointer, std::string("expected ") + what + ": one of " + known + ", got " + v.dump());
    }
    return v.get<std::string>();
}

double get_positive(const json &v, const std::string &pointer, const char *what) {
    double d = get_real(v, pointer, what);
    if (!(d > 0)) fail_here(pointer, std::string("expected a positive ") + what + ", got " + v.dump());
    return d;
}

double get_unit(const json &v, const std::string &pointer, const char *what, bool open_low) {
    double d = get_real(v, pointer, what);
    if (d > 1 || d < 0 || (open_low && d == 0)) {
        fail_here(pointer, std::string(what) + " " + v.dump() + " is outside " + (open_low ? "(0, 1]" : "[0, 1]"));
    }
    return d;
}

void parse_threshold(const json &v, const std::string &pointer, PolicySpec &out) {
    out.threshold = static_cast<int>(get_uint(v, pointer, 0, 10, "a threshold"));
    out.label = "threshold:" + std::to_string(out.threshold);
}

void parse_file(const json &v, const std::string &pointer, PolicySpec &out) {
    if (!v.is_string() || v.get<std::string>().empty()) fail_here(pointer, "expected a policy file name");
    out.path = v.get<std::string>();
    out.label = out.path;
}

// --abstraction's form: "time=T,battery=B,storage=S,difficulty=D", any
// subset, each key once.
void parse_abstraction(const json &v, const std::string &pointer, LearnSpec &l, std::vector<std::string> &set_by) {
    const std::string form = " (expected \"KEY=N[,KEY=N...]\" with KEY one of time, battery, storage, difficulty)";
    if (!v.is_string() || v.get<std::string>().empty()) fail_here(pointer, "expected an abstraction" + form);
    const std::string text = v.get<std::string>();
    std::size_t start = 0;
    for (;;) {
        const std::size_t comma = text.find(',', start);
        const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        const std::size_t eq = item.find('=');
        if (eq == std::string::npos || eq == 0 || eq + 1 == item.size() ||
            item.find_first_not_of("0123456789", eq + 1) != std::string::npos || item.size() - eq > 8) {
            fail_here(pointer, "'" + item + "' is not KEY=N" + form);
        }
        const std::string key = item.substr(0, eq);
        const std::uint32_t n = static_cast<std::uint32_t>(std::stoul(item.substr(eq + 1)));
        const std::string member = key + "_bins";
        if (key != "time" && key != "battery" && key != "storage" && key != "difficulty") {
            fail_here(pointer, "unknown key '" + key + "'" + form);
        }
        if (std::find(set_by.begin(), set_by.end(), member) != set_by.end()) {
            fail_here(pointer, "'" + key + "' is given twice (here or as \"" + member + "\")");
        }
        set_by.push_back(member);
        if (n < 1 || n > ROVER_MAX_BINS) {
            fail_here(pointer, key + " = " + std::to_string(n) + " is out of range [1, " + std::to_string(ROVER_MAX_BINS) + "]");
        }
        if (key == "time") l.time_bins = n;
        else if (key == "battery") l.battery_bins = n;
        else if (key == "storage") l.storage_bins = n;
        else l.difficulty_bins = n;
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
}

const char *const kLearnKeys =
    "episodes, algorithm, actions, alpha, epsilon, initial_q, lambda, time_bins, battery_bins, storage_bins, "
    "difficulty_bins, abstraction, warm_start, warm_start_policy, warm_start_episodes, warm_start_seed, potential, "
    "shaping, shaping_time_step, shaping_battery_step";

// One member of a {"learn": {...}} object; false for an unknown key.
bool parse_learn_member(const std::string &k, const json &v, const std::string &p, LearnSpec &l,
                        std::vector<std::string> &bins_set) {
    auto bins = [&](std::uint32_t &field, std::uint64_t hi) {
        if (std::find(bins_set.begin(), bins_set.end(), k) != bins_set.end()) {
            fail_here(p, "'" + k + "' is also given by \"abstraction\"");
        }
        bins_set.push_back(k);
        field = static_cast<std::uint32_t>(get_uint(v, p, 1, hi, "a bin count"));
    };
    if (k == "episodes") {
        l.episodes = get_uint(v, p, 1, ROVER_MAX_EPISODES, "a number of learning episodes");
    } else if (k == "algorithm") {
        const std::string name = one_of(v, p, "a learning algorithm", {"mc", "mc-every", "q", "sarsa", "hierarchical"});
        if (rover_learner_algorithm_parse(name.c_str(), &l.algorithm) != ROVER_OK) fail_here(p, rover_last_error());
    } else if (k == "actions") {
        l.actions = one_of(v, p, "an action set", {"macro", "primitive"}) == "primitive" ? ROVER_ACTIONS_PRIMITIVE
                                                                                          : ROVER_ACTIONS_MACRO;
    } else if (k == "alpha") {
        l.alpha = get_unit(v, p, "learning rate", true);
    } else if (k == "epsilon") {
        l.epsilon = get_unit(v, p, "exploration probability", false);
    } else if (k == "initial_q") {
        l.initial_q = get_real(v, p, "initial Q value");
    } else if (k == "lambda") {
        l.lambda = get_unit(v, p, "trace decay", false);
        l.lambda_given = true;
    } else if (k == "time_bins" || k == "battery_bins" || k == "storage_bins") {
        bins(k == "time_bins" ? l.time_bins : k == "battery_bins" ? l.battery_bins : l.storage_bins, ROVER_MAX_BINS);
    } else if (k == "difficulty_bins") {
        bins(l.difficulty_bins, 3);
    } else if (k == "abstraction") {
        parse_abstraction(v, p, l, bins_set);
    } else if (k == "warm_start") {
        l.warm_start = get_string(v, p, "a macro learner file");
    } else if (k == "warm_start_policy") {
        l.warm_start_policy = get_string(v, p, "a policy: threshold:K or a policy file");
        if (is_threshold_spec(l.warm_start_policy)) threshold_of(l.warm_start_policy, p);
    } else if (k == "warm_start_episodes") {
        l.warm_start_episodes = get_uint(v, p, 1, ROVER_MAX_EPISODES, "a number of episodes");
    } else if (k == "warm_start_seed") {
        l.warm_start_seed = get_uint(v, p, 0, UINT64_MAX, "a seed");
        l.warm_start_seed_given = true;
    } else if (k == "potential") {
        l.potential = get_string(v, p, "a solver-policy file");
    } else if (k == "shaping") {
        one_of(v, p, "a shaping", {"solver"});
        l.shaping_solver = true;
    } else if (k == "shaping_time_step") {
        l.shaping_time_step = get_positive(v, p, "time step (hours)");
    } else if (k == "shaping_battery_step") {
        l.shaping_battery_step = get_positive(v, p, "battery step (Ah)");
    } else {
        return false;
    }
    return true;
}

void parse_learn(const json &v, const std::string &pointer, PolicySpec &out) {
    if (!v.is_object()) fail_here(pointer, "expected an object of learner settings, got " + type_name(v));
    LearnSpec &l = out.learn;
    std::vector<std::string> bins_set;
    for (auto it = v.begin(); it != v.end(); ++it) {
        if (!parse_learn_member(it.key(), *it, step(pointer, it.key()), l, bins_set)) {
            fail_here(step(pointer, it.key()), "unknown learner setting '" + it.key() + "' (known: " + kLearnKeys + ")");
        }
    }
    // The rules of `rover-mdp learn`'s options, by the names of this file.
    auto needs = [&](const char *a, bool ok, const std::string &why) {
        if (v.contains(a) && !ok) fail_here(step(pointer, a), why);
    };
    if (!v.contains("episodes")) fail_here(pointer, "the learner settings need \"episodes\"");
    needs("lambda", l.algorithm == ROVER_LEARNER_SARSA, "\"lambda\" is the trace decay of \"algorithm\": \"sarsa\" only");
    needs("warm_start", l.actions == ROVER_ACTIONS_PRIMITIVE,
          "\"warm_start\" starts a primitive-action learner from a macro one: give \"actions\": \"primitive\"");
    needs("warm_start", !v.contains("warm_start_policy"), "give \"warm_start\" or \"warm_start_policy\", not both");
    needs("warm_start_episodes", v.contains("warm_start_policy"), "\"warm_start_episodes\" needs \"warm_start_policy\"");
    needs("warm_start_seed", v.contains("warm_start_policy"), "\"warm_start_seed\" needs \"warm_start_policy\"");
    needs("potential", !l.shaping_solver, "give \"potential\" or \"shaping\", not both");
    needs("shaping_time_step", l.shaping_solver, "\"shaping_time_step\" needs \"shaping\": \"solver\"");
    needs("shaping_battery_step", l.shaping_solver, "\"shaping_battery_step\" needs \"shaping\": \"solver\"");
    if (l.difficulty_bins == 2) {
        fail_here(pointer, "2 difficulty bins are not allowed (1: not binned, 3: one per difficulty)");
    }
    out.label = "learn:" + v.dump();
}

void parse_solve(const json &v, const std::string &pointer, PolicySpec &out) {
    if (!v.is_object()) fail_here(pointer, "expected an object of solver settings (may be {}), got " + type_name(v));
    SolveSpec &s = out.solve;
    rover_solver_options d;
    if (rover_solver_options_init(&d, ROVER_SOLVER_OPTIONS_VERSION) != ROVER_OK) throw SweepError(rover_last_error());
    s.actions = d.actions;
    s.time_step = d.time_step;
    s.battery_step = d.battery_step;
    s.belief_runs = d.belief_runs;
    s.memory_limit_mb = d.memory_limit / 1000000u;
    // As `solve --precision`: the preset's grid for the action set, a step
    // given beside it overriding the preset's (applied after the loop, since
    // the preset depends on "actions", which may come later).
    int precision = ROVER_SOLVER_PRECISION_DEFAULT;
    bool time_step_given = false, battery_step_given = false;
    for (auto it = v.begin(); it != v.end(); ++it) {
        const std::string p = step(pointer, it.key());
        const std::string &k = it.key();
        if (k == "actions") {
            s.actions = one_of(*it, p, "an action set", {"macro", "primitive"}) == "macro" ? ROVER_SOLVER_MACRO
                                                                                           : ROVER_SOLVER_PRIMITIVE;
        } else if (k == "time_step") {
            s.time_step = get_positive(*it, p, "time step (hours)");
            time_step_given = true;
        } else if (k == "battery_step") {
            s.battery_step = get_positive(*it, p, "battery step (Ah)");
            battery_step_given = true;
        } else if (k == "precision") {
            precision = one_of(*it, p, "a precision", {"default", "fine"}) == "fine" ? ROVER_SOLVER_PRECISION_FINE
                                                                                     : ROVER_SOLVER_PRECISION_DEFAULT;
        } else if (k == "belief_runs") {
            s.belief_runs = static_cast<std::uint32_t>(get_uint(*it, p, 1, 64, "a number of belief runs"));
        } else if (k == "memory_limit") {
            s.memory_limit_mb = get_uint(*it, p, 1, 1000000, "a memory limit in MB");
        } else {
            fail_here(p, "unknown solver setting '" + k +
                             "' (known: actions, precision, time_step, battery_step, belief_runs, memory_limit)");
        }
    }
    d.actions = s.actions;
    if (rover_solver_options_preset(&d, precision) != ROVER_OK) throw SweepError(rover_last_error());
    if (!time_step_given) s.time_step = d.time_step;
    if (!battery_step_given) s.battery_step = d.battery_step;
    out.label = "solve:" + v.dump();
}

rover_solver_options solver_options(int actions, double time_step, double battery_step, std::uint32_t threads) {
    rover_solver_options o;
    if (rover_solver_options_init(&o, ROVER_SOLVER_OPTIONS_VERSION) != ROVER_OK) throw SweepError(rover_last_error());
    o.actions = actions;
    o.time_step = time_step;
    o.battery_step = battery_step;
    o.threads = threads;
    return o;
}

Policy load_policy(const rover_model *model, const std::string &path, const std::string &what) {
    // The swept parameters change the model's fingerprint: a file is applied
    // to every combination, as `evaluate --allow-model-mismatch`.
    rover_policy *p = nullptr;
    rover_load_report report = ROVER_LOAD_REPORT_INIT;
    check(rover_policy_load_ext(&p, model, path.c_str(), ROVER_LOAD_ALLOW_MODEL_MISMATCH, &report), what);
    return Policy(p);
}

// A solve of the cell's model and one of its policies: the stored choice
// (what a potential reads), or with `lower_bound` the policy whose value
// rover_solver_lower() simulates: the lookahead where it covers the model
// (it refuses the others with ROVER_E_INVALID_ARGUMENT), else the stored
// choice, so that a solve cell's bracket is rover-mdp solve's.
Policy solve(const rover_model *model, const rover_solver_options &o, const std::string &what, double *upper,
             bool lower_bound = false) {
    rover_solver *sv = nullptr;
    check(rover_solver_create(&sv, model, &o), what + ": cannot create the solver");
    Solver solver(sv);
    check(rover_solver_run(solver.get(), nullptr, nullptr), what + ": the solve failed");
    if (upper) check(rover_solver_upper(solver.get(), upper), what);
    rover_policy *p = nullptr;
    if (lower_bound) {
        const int status = rover_solver_lookahead_policy(solver.get(), &p);
        if (status == ROVER_OK) return Policy(p);
        if (status != ROVER_E_INVALID_ARGUMENT) check(status, what + ": the lookahead");
    }
    check(rover_solver_policy(solver.get(), &p), what);
    return Policy(p);
}

// The learner of a cell, before any learning episode: created with the
// settings, then (as `rover-mdp learn`) its potential, then its warm start.
Learner make_learner(const LearnSpec &l, const rover_model *model, std::uint64_t seed, std::uint32_t threads,
                     const std::string &where, bool warm_start_runs) {
    rover_abstraction *ap = nullptr;
    check(rover_abstraction_create(&ap, model, l.time_bins, l.battery_bins, l.storage_bins, l.difficulty_bins),
          where + ": abstraction");
    Abstraction abstraction(ap);
    rover_learner_options o = ROVER_LEARNER_OPTIONS_INIT;
    o.algorithm = l.algorithm;
    o.actions = l.actions;
    o.abstraction = abstraction.get();
    o.seed = seed;
    o.alpha = l.alpha;
    o.epsilon = l.epsilon;
    o.initial_q = l.initial_q;
    rover_learner *lp = nullptr;
    check(rover_learner_create_ext(&lp, model, &o), where + ": learner");
    Learner learner(lp);
    if (l.algorithm == ROVER_LEARNER_SARSA) check(rover_learner_set(lp, "lambda", l.lambda), where + ": lambda");
    if (!l.potential.empty()) {
        Policy p = load_policy(model, l.potential, where + ": potential");
        check(rover_learner_set_potential(lp, p.get()), where + ": potential");
    } else if (l.shaping_solver && warm_start_runs) {
        const int actions = l.actions == ROVER_ACTIONS_PRIMITIVE ? ROVER_SOLVER_PRIMITIVE : ROVER_SOLVER_MACRO;
        Policy p = solve(model, solver_options(actions, l.shaping_time_step, l.shaping_battery_step, threads),
                         where + ": shaping", nullptr);
        check(rover_learner_set_potential(lp, p.get()), where + ": shaping");
    } else if (l.shaping_solver) {
        // The check before running: the solver's options only.
        const int actions = l.actions == ROVER_ACTIONS_PRIMITIVE ? ROVER_SOLVER_PRIMITIVE : ROVER_SOLVER_MACRO;
        rover_solver_options so = solver_options(actions, l.shaping_time_step, l.shaping_battery_step, threads);
        rover_solver *sv = nullptr;
        check(rover_solver_create(&sv, model, &so), where + ": shaping");
        rover_solver_destroy(sv);
    }
    if (!l.warm_start_policy.empty()) {
        Policy p;
        if (is_threshold_spec(l.warm_start_policy)) {
            rover_policy *tp = nullptr;
            check(rover_policy_create_threshold(&tp, std::stoi(l.warm_start_policy.substr(10))), where);
            p.reset(tp);
        } else {
            p = load_policy(model, l.warm_start_policy, where + ": warm_start_policy");
        }
        const std::uint64_t ws = l.warm_start_seed_given ? l.warm_start_seed : seed + 1;
        if (warm_start_runs) {
            check(rover_learner_warm_start_policy(lp, p.get(), l.warm_start_episodes, ws), where + ": warm_start_policy");
        }
    }
    if (!l.warm_start.empty()) {
        rover_learner *from = nullptr;
        check(rover_learner_load(&from, model, l.warm_start.c_str(), ROVER_LOAD_ALLOW_MODEL_MISMATCH),
              where + ": warm_start");
        Learner source(from);
        if (warm_start_runs) check(rover_learner_warm_start(lp, source.get()), where + ": warm_start");
    }
    return learner;
}

}  // namespace

std::map<std::string, PolicyParser> &policy_kinds() {
    static std::map<std::string, PolicyParser> kinds = {
        {"threshold", parse_threshold},
        {"file", parse_file},
        {"learn", parse_learn},
        {"solve", parse_solve},
    };
    return kinds;
}

void parse_policy(const json &v, const std::string &pointer, PolicySpec &out) {
    out.given = v;
    if (v.is_string()) {
        const std::string s = v.get<std::string>();
        if (is_threshold_spec(s)) {
            out.kind = "threshold";
            out.threshold = threshold_of(s, pointer);
            out.label = s;
            return;
        }
        out.kind = "file";
        parse_file(v, pointer, out);
        return;
    }
    if (!v.is_object()) {
        fail_here(pointer, "expected a policy: \"threshold:K\", a file name or an object {\"<kind>\": ...}, got " +
                               type_name(v));
    }
    if (v.size() != 1) {
        fail_here(pointer, "a policy object has exactly one member, its kind (got " + std::to_string(v.size()) + ")");
    }
    const std::string kind = v.begin().key();
    auto &kinds = policy_kinds();
    auto found = kinds.find(kind);
    if (found == kinds.end()) {
        std::string known;
        for (const auto &k : kinds) known += (known.empty() ? "" : ", ") + k.first;
        fail_here(step(pointer, kind), "unknown policy kind '" + kind + "' (known: " + known + ")");
    }
    out.kind = kind;
    found->second(v.begin().value(), step(pointer, kind), out);
}

void resolve_paths(PolicySpec &ps, const std::string &base_dir) {
    if (ps.kind == "file") ps.path = resolve(base_dir, ps.path);
    LearnSpec &l = ps.learn;
    if (!l.warm_start.empty()) l.warm_start = resolve(base_dir, l.warm_start);
    if (!l.warm_start_policy.empty() && !is_threshold_spec(l.warm_start_policy)) {
        l.warm_start_policy = resolve(base_dir, l.warm_start_policy);
    }
    if (!l.potential.empty()) l.potential = resolve(base_dir, l.potential);
}

void validate_policy(const PolicySpec &ps, const rover_model *base, const std::string &source,
                     const std::string &pointer) {
    try {
        if (ps.kind == "file") {
            load_policy(base, ps.path, "policy file");
        } else if (ps.kind == "learn") {
            make_learner(ps.learn, base, 0, 1, "learner", false);
        } else if (ps.kind == "solve") {
            const SolveSpec &s = ps.solve;
            rover_solver_options o = solver_options(s.actions, s.time_step, s.battery_step, 1);
            o.belief_runs = s.belief_runs;
            o.memory_limit = s.memory_limit_mb * 1000000ull;
            rover_solver *sv = nullptr;
            check(rover_solver_create(&sv, base, &o), "solver");
            rover_solver_destroy(sv);
        }
    } catch (const SweepError &e) {
        const std::string at = ps.kind == "learn" || ps.kind == "solve" ? step(pointer, ps.kind) : pointer;
        throw SpecError(source + ": at " + at + ": " + e.what());
    }
}

Policy make_policy(const PolicySpec &ps, const rover_model *model, const Cell &cell, std::uint32_t threads,
                   json &line, const std::string &where) {
    if (ps.kind == "threshold") {
        rover_policy *pp = nullptr;
        check(rover_policy_create_threshold(&pp, ps.threshold), where);
        return Policy(pp);
    }
    if (ps.kind == "file") return load_policy(model, ps.path, where);
    if (ps.kind == "learn") {
        const std::uint64_t seed = learn_seed(cell.seed);
        Learner learner = make_learner(ps.learn, model, seed, threads, where, true);
        check(rover_learner_run(learner.get(), ps.learn.episodes), where + ": learning");
        rover_policy *pp = nullptr;
        check(rover_learner_policy(learner.get(), &pp), where + ": learned policy");
        line["learn_seed"] = seed;
        return Policy(pp);
    }
    if (ps.kind == "solve") {
        const SolveSpec &s = ps.solve;
        rover_solver_options o = solver_options(s.actions, s.time_step, s.battery_step, threads);
        o.belief_runs = s.belief_runs;
        o.memory_limit = s.memory_limit_mb * 1000000ull;
        double upper = 0;
        Policy p = solve(model, o, where, &upper, true);
        line["upper"] = upper;
        return p;
    }
    throw SweepError(where + ": policy kind '" + ps.kind + "' has no runner");
}

}  // namespace rover_sweep
