// experiment learners: every learner (algorithm x action set) learned from
// several seeds, its greedy policy evaluated at log-spaced checkpoints on
// common random numbers, against the solver's bracket (docs/learners.md).
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/experimental.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "commands.hpp"
#include "solver_handle.hpp"
#include "output.hpp"
#include "plot.hpp"

namespace rover_cli {

namespace {

// The paper's learner and the four others over both action sets, and the
// finer primitive learner of docs/learners.md ("longer runs") that shows
// what an abstraction with the battery and less exploration buy.
const char *const kDefaultLearners = "mc,mc-every,q,sarsa,hierarchical,mc(actions=primitive,time=12,battery=4,epsilon=0.1)";

struct ExperimentOptions {
    std::string params;
    std::string learners = kDefaultLearners;
    std::string actions = "both";
    std::uint64_t seeds = 5;
    std::uint64_t seed = kDefaultSeed;
    std::uint64_t episodes = 1000000;
    std::uint64_t first = 1000;
    std::uint64_t per_decade = 2;
    std::uint64_t eval_episodes = 10000;
    std::uint64_t final_episodes = 100000;
    std::uint64_t eval_seed = 1000003;
    std::uint64_t time_bins = 6;
    double alpha = library_learner_defaults().alpha;
    double epsilon = library_learner_defaults().epsilon;
    double lambda = 0.8;
    std::uint32_t threads = 0;
    std::string format = "table";
    std::string plot;  // --plot DIR
};

struct Arm {
    std::string name;      // "q", "q-primitive", "mc-primitive(time=12,battery=4,epsilon=0.1)"
    std::string algorithm;
    int algorithm_value = 0;
    int actions = ROVER_ACTIONS_MACRO;
    // The experiment's settings with the item's own options applied.
    std::uint32_t time_bins = 6, battery_bins = 1, storage_bins = 1, difficulty_bins = 1;
    double alpha = 0.0, epsilon = 0.0, lambda = 0.0;
};

// One learning run: the greedy policy's mean at each checkpoint, then on the final episodes.
struct Run {
    std::vector<double> curve;
    double final_mean = 0.0;
};

std::vector<std::uint64_t> checkpoints(std::uint64_t first, std::uint64_t last, std::uint64_t per_decade) {
    std::vector<std::uint64_t> out;
    for (std::uint64_t k = 0;; ++k) {
        const double x = static_cast<double>(first) * std::pow(10.0, static_cast<double>(k) / static_cast<double>(per_decade));
        const auto n = static_cast<std::uint64_t>(std::llround(x));
        if (n >= last) break;
        if (out.empty() || n > out.back()) out.push_back(n);
    }
    out.push_back(last);
    return out;
}

struct Plan {
    const rover_model *model;
    std::vector<Arm> arms;
    std::vector<std::uint64_t> points;
    std::uint64_t seeds, seed, eval_episodes, final_episodes, eval_seed;
};

double policy_mean(const rover_model *model, const rover_policy *p, std::uint64_t episodes, std::uint64_t seed) {
    rover_summary s{};
    // One thread per evaluation: the runs themselves are spread over the workers.
    check(rover_evaluate(model, p, episodes, seed, 1, &s, nullptr, 0), "cannot evaluate a learner's policy");
    return s.mean;
}

Run learn_one(const Plan &plan, const Arm &arm, std::uint64_t seed, LearnProgress &progress, std::size_t index) {
    LearnSettings ls;
    ls.time_bins = arm.time_bins;
    ls.battery_bins = arm.battery_bins;
    ls.storage_bins = arm.storage_bins;
    ls.difficulty_bins = arm.difficulty_bins;
    ls.seed = seed;
    ls.alpha = arm.alpha;
    ls.epsilon = arm.epsilon;
    ls.algorithm = arm.algorithm_value;
    ls.actions = arm.actions;
    ls.lambda = arm.lambda;
    Learner learner = create_learner(plan.model, ls);
    LearnerReport report(learner.get(), &progress, index, plan.points.back(), false);
    Run run;
    std::uint64_t done = 0;
    for (std::uint64_t point : plan.points) {
        check(rover_learner_run(learner.get(), point - done), "learning failed");
        done = point;
        rover_policy *pr = nullptr;
        check(rover_learner_policy(learner.get(), &pr), "cannot extract the learned policy");
        Policy policy(pr);
        // Common random numbers: every learner, seed and checkpoint on the same episodes.
        run.curve.push_back(policy_mean(plan.model, policy.get(), plan.eval_episodes, plan.eval_seed));
        if (point == plan.points.back()) {
            run.final_mean = policy_mean(plan.model, policy.get(), plan.final_episodes, plan.eval_seed);
        }
    }
    return run;
}

// runs[arm][seed], learned by `workers` threads; the result does not depend on their number.
std::vector<std::vector<Run>> run_all(const Plan &plan, unsigned workers) {
    const std::size_t jobs = plan.arms.size() * plan.seeds;
    std::vector<std::vector<Run>> runs(plan.arms.size(), std::vector<Run>(plan.seeds));
    LearnProgress progress(strf("experiment: %zu learning runs", jobs), plan.points.back() * jobs, jobs);
    run_jobs(jobs, workers, [&](std::size_t j) {
        const std::size_t arm = j / plan.seeds, k = j % plan.seeds;
        runs[arm][k] = learn_one(plan, plan.arms[arm], plan.seed + k, progress, j);
    });
    return runs;
}

rover_summary summarize(const std::vector<double> &v) {
    rover_summary s{};
    check(rover_summarize(v.data(), v.size(), &s), "cannot summarize");
    return s;
}

// Half-width of the 95% t interval of a mean over seeds (0 with one seed).
double ci95(const rover_summary &s) {
    if (s.episodes < 2) return 0.0;
    double lo = 0, hi = 0;
    check(rover_mean_ci(&s, 0.95, &lo, &hi), "cannot compute an interval");
    return (hi - lo) / 2.0;
}

// The items of --learners: commas inside an item's parentheses do not split it.
std::vector<std::string> split_items(const std::string &text) {
    std::vector<std::string> items(1);
    int depth = 0;
    for (char ch : text) {
        if (ch == '(') ++depth;
        if (ch == ')' && --depth < 0) throw UsageError("--learners: a ')' without its '(' in '" + text + "'");
        if (ch == ',' && depth == 0) {
            items.emplace_back();
        } else {
            items.back() += ch;
        }
    }
    if (depth != 0) throw UsageError("--learners: a '(' without its ')' in '" + text + "'");
    return items;
}

// An item is ALGORITHM or ALGORITHM(KEY=VALUE,...): its own abstraction
// (time, battery, storage, difficulty bins), alpha, epsilon, lambda, and
// actions=macro|primitive to run it over one action set only (it is left out
// when --actions does not include that set). docs/learners.md, "The experiment".
std::vector<Arm> parse_arms(const ExperimentOptions &o, const rover_model *model) {
    const std::string &actions = o.actions;
    std::vector<int> sets;
    if (actions == "macro") sets = {ROVER_ACTIONS_MACRO};
    else if (actions == "primitive") sets = {ROVER_ACTIONS_PRIMITIVE};
    else if (actions == "both") sets = {ROVER_ACTIONS_MACRO, ROVER_ACTIONS_PRIMITIVE};
    else throw UsageError("--actions: '" + actions + "' is not one of macro, primitive, both");
    const std::string known = " (keys: actions, time, battery, storage, difficulty, alpha, epsilon, lambda)";
    const int storage_capacity = static_cast<int>(model_param(model, "storage_capacity"));
    std::vector<Arm> arms;
    for (int set : sets) {
        for (const std::string &item : split_items(o.learners)) {
            const std::size_t open = item.find('(');
            const std::string name = item.substr(0, open);
            int value = -1;
            if (rover_learner_algorithm_parse(name.c_str(), &value) != ROVER_OK) {
                std::string names;
                const char *n = nullptr;
                for (int a = 0; rover_learner_algorithm_name(a, &n) == ROVER_OK; ++a) {
                    names += std::string(names.empty() ? "" : ", ") + n;
                }
                throw UsageError("--learners: '" + name + "' is not one of " + names);
            }
            Arm a;
            a.algorithm = name;
            a.algorithm_value = value;
            a.actions = set;
            a.time_bins = static_cast<std::uint32_t>(o.time_bins);
            a.alpha = o.alpha;
            a.epsilon = o.epsilon;
            a.lambda = o.lambda;
            std::string own;  // the item's options but actions=, in the order given
            int pinned = -1;
            if (open != std::string::npos) {
                if (item.back() != ')' || item.size() == open + 2) {
                    throw UsageError("--learners: '" + item + "' is not ALGORITHM(KEY=VALUE,...)" + known);
                }
                std::vector<std::string> seen;
                for (const std::string &kv : split_list(item.substr(open + 1, item.size() - open - 2))) {
                    const std::size_t eq = kv.find('=');
                    if (eq == std::string::npos || eq == 0) {
                        throw UsageError("--learners: '" + kv + "' in '" + item + "' is not KEY=VALUE" + known);
                    }
                    const std::string key = kv.substr(0, eq), v = kv.substr(eq + 1);
                    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
                        throw UsageError("--learners: '" + key + "' is given twice in '" + item + "'");
                    }
                    seen.push_back(key);
                    const std::string what = "--learners " + name + " " + key;
                    if (key == "actions") {
                        if (v == "macro") pinned = ROVER_ACTIONS_MACRO;
                        else if (v == "primitive") pinned = ROVER_ACTIONS_PRIMITIVE;
                        else throw UsageError(what + ": '" + v + "' is not one of macro, primitive");
                        continue;
                    }
                    if (key == "time") {
                        a.time_bins = static_cast<std::uint32_t>(parse_uint(what, v, 1, ROVER_MAX_BINS));
                    } else if (key == "battery") {
                        a.battery_bins = static_cast<std::uint32_t>(parse_uint(what, v, 1, ROVER_MAX_BINS));
                    } else if (key == "storage") {
                        a.storage_bins = static_cast<std::uint32_t>(
                            parse_uint(what, v, 1, static_cast<std::uint64_t>(storage_capacity) + 1));
                    } else if (key == "difficulty") {
                        a.difficulty_bins = static_cast<std::uint32_t>(parse_uint(what, v, 1, 3));
                        if (a.difficulty_bins == 2) {
                            throw UsageError(what + ": 2 bins are not allowed (1: not binned, 3: one per difficulty)");
                        }
                    } else if (key == "alpha") {
                        a.alpha = parse_real(what, v, 0.0, 1.0, true, false);
                    } else if (key == "epsilon") {
                        a.epsilon = parse_real(what, v, 0.0, 1.0);
                    } else if (key == "lambda") {
                        a.lambda = parse_real(what, v, 0.0, 1.0);
                    } else {
                        throw UsageError("--learners: unknown key '" + key + "' in '" + item + "'" + known);
                    }
                    own += (own.empty() ? "" : ",") + kv;
                }
            }
            if (pinned >= 0 && pinned != set) continue;
            a.name = (set == ROVER_ACTIONS_MACRO ? name : name + "-primitive") + (own.empty() ? "" : "(" + own + ")");
            for (const Arm &b : arms) {
                if (b.name == a.name) throw UsageError("--learners: '" + a.name + "' is given twice");
            }
            arms.push_back(a);
        }
    }
    if (arms.empty()) throw UsageError("--learners: no learner runs over the action sets of --actions " + actions);
    return arms;
}

int run_experiment(const ExperimentOptions &o) {
    Model model = load_model(o.params);
    Plan plan{};
    plan.model = model.get();
    plan.arms = parse_arms(o, model.get());
    plan.seeds = o.seeds;
    plan.seed = o.seed;
    const std::uint64_t episodes = o.episodes;
    plan.points = checkpoints(std::min(o.first, episodes), episodes, o.per_decade);
    plan.eval_episodes = o.eval_episodes;
    plan.final_episodes = o.final_episodes;
    plan.eval_seed = o.eval_seed;
    const std::uint32_t threads = o.threads;
    const std::string &format = o.format;
    // Found before the run, so that a missing script does not cost the whole experiment.
    const std::string script = o.plot.empty() ? "" : plot_script("ROVER_MDP_EXPERIMENT_PLOT", ROVER_CLI_EXPERIMENT_PLOT);
    if (!o.plot.empty()) check_plot_dir(o.plot, "learners");

    // The optimum's bracket for each action set in the experiment, at the solver's default grid.
    struct Bound {
        double upper = 0.0;
        rover_summary lower{};
    };
    Bound bounds[2];
    bool need[2] = {false, false};
    for (const Arm &a : plan.arms) need[a.actions] = true;
    for (int set = 0; set < 2; ++set) {
        if (!need[set]) continue;
        ProgressMeter meter(std::string("solving the ") + (set == 0 ? "macro" : "primitive") + " problem for the bounds", 1.0);
        rover_solver_options so = ROVER_SOLVER_OPTIONS_INIT;
        so.actions = set == 0 ? ROVER_SOLVER_MACRO : ROVER_SOLVER_PRIMITIVE;
        so.threads = threads;
        rover_solver *raw = nullptr;
        check(rover_solver_create(&raw, model.get(), &so), "cannot create the solver");
        Solver solver(raw);
        check(rover_solver_run(solver.get(), progress_enabled() ? solver_progress : nullptr, &meter), "the solve failed");
        progress_line(std::string("simulating the ") + (set == 0 ? "macro" : "primitive") + " solver's policy");
        check(rover_solver_upper(solver.get(), &bounds[set].upper), "cannot read the bound");
        // On the seed reserved for lower bounds, not the learners' evaluation seed.
        check(rover_solver_lower(solver.get(), plan.final_episodes, kLowerBoundSeed, threads, &bounds[set].lower),
              "cannot simulate the solver's policy");
    }
    progress_done();

    const auto runs = run_all(plan, worker_count(threads));

    // The paper's learner is the reference of the tests, when it is in the experiment.
    std::size_t ref = plan.arms.size();
    for (std::size_t i = 0; i < plan.arms.size(); ++i) {
        if (plan.arms[i].name == "mc") ref = i;
    }
    auto finals = [&](std::size_t arm) {
        std::vector<double> v;
        for (const Run &r : runs[arm]) v.push_back(r.final_mean);
        return v;
    };
    const double upper = bounds[need[0] ? 0 : 1].upper;  // the macro bound when the macro set is in the experiment
    auto pct = [](double x, double u) { return u > 0 ? 100.0 * x / u : 0.0; };
    // Where a mean lies as a share of its action set's optimum, which lies in
    // [lower mean, upper]: from mean / upper to mean / lower (null when a bound is not positive).
    auto of_optimum = [&](double x, int set) {
        const double u = bounds[set].upper, l = bounds[set].lower.mean;
        return u > 0 && l > 0 ? ojson::array({100.0 * x / u, 100.0 * x / l}) : ojson(nullptr);
    };

    ojson js = ojson::array();
    for (std::size_t i = 0; i < plan.arms.size(); ++i) {
        const Arm &arm = plan.arms[i];
        const double u = bounds[arm.actions].upper;
        ojson curve = ojson::array();
        for (std::size_t c = 0; c < plan.points.size(); ++c) {
            std::vector<double> v;
            for (const Run &r : runs[i]) v.push_back(r.curve[c]);
            const rover_summary s = summarize(v);
            curve.push_back({{"episodes", plan.points[c]},
                             {"mean", s.mean},
                             {"ci95", ci95(s)},
                             {"percent_of_upper", pct(s.mean, u)}});
        }
        const rover_summary f = summarize(finals(i));
        ojson jf = {{"mean", f.mean}, {"se", f.se}, {"ci95", ci95(f)}, {"percent_of_upper", pct(f.mean, u)},
                    {"percent_of_optimum", of_optimum(f.mean, arm.actions)}, {"episodes", plan.final_episodes}};
        ojson j = {{"name", arm.name}, {"algorithm", arm.algorithm},
                   {"actions", arm.actions == ROVER_ACTIONS_MACRO ? "macro" : "primitive"},
                   {"abstraction",
                    {{"time_bins", arm.time_bins}, {"battery_bins", arm.battery_bins},
                     {"storage_bins", arm.storage_bins}, {"difficulty_bins", arm.difficulty_bins}}},
                   {"settings", {{"alpha", arm.alpha}, {"epsilon", arm.epsilon}, {"lambda", arm.lambda}}},
                   {"curve", curve}, {"final", jf}};
        if (ref < plan.arms.size() && i != ref && plan.seeds >= 2) {
            bool degenerate = false;
            const rover_ttest_result t = ttest(f, summarize(finals(ref)), ROVER_TTEST_WELCH, 0.95, degenerate);
            j["vs_mc"] = {{"difference", t.difference}, {"t", std::isfinite(t.t) ? ojson(t.t) : ojson(nullptr)},
                          {"df", std::isfinite(t.df) ? ojson(t.df) : ojson(nullptr)}, {"p", t.p_value},
                          {"test", "welch"}};
        }
        js.push_back(j);
    }

    if (format == "json" || !o.plot.empty()) {
        ojson j;
        j["model_fingerprint"] = model_fingerprint_hex(model.get());
        j["seeds"] = plan.seeds;
        j["first_seed"] = plan.seed;
        j["episodes"] = episodes;
        j["eval_episodes"] = plan.eval_episodes;
        j["final_episodes"] = plan.final_episodes;
        j["eval_seed"] = plan.eval_seed;
        // The experiment's defaults; each learner's own are in its entry.
        j["abstraction"] = {{"time_bins", o.time_bins}};
        j["settings"] = {{"alpha", o.alpha}, {"epsilon", o.epsilon}, {"lambda", o.lambda}};
        j["learners"] = js;
        ojson opt;
        opt["upper"] = upper;
        opt["actions"] = need[0] ? "macro" : "primitive";
        for (int set = 0; set < 2; ++set) {
            if (!need[set]) continue;
            ojson lo = summary_json(bounds[set].lower);
            lo["episodes"] = bounds[set].lower.episodes;
            lo["seed"] = kLowerBoundSeed;
            lo["policy"] = "lookahead";
            opt[set == 0 ? "macro" : "primitive"] = {{"upper", bounds[set].upper}, {"lower", lo}};
        }
        if (need[0] && need[1]) {
            // The macro optimum in [its lower, its upper], as a share of the primitive optimum.
            const double pu = bounds[1].upper, pl = bounds[1].lower.mean;
            opt["macro"]["percent_of_primitive_optimum"] =
                pu > 0 && pl > 0 ? ojson::array({100.0 * bounds[0].lower.mean / pu, std::min(100.0, 100.0 * bounds[0].upper / pl)})
                                 : ojson(nullptr);
        }
        opt["grid"] = "the solver's default (1/32 h x 0.1 Ah)";
        j["optimum"] = opt;
        // The plot reads the JSON document (saved beside it), whatever the
        // format; it runs first, so that a failed plot prints nothing.
        if (!o.plot.empty()) plot_experiment(script, o.plot, "learners", j);
        if (format == "json") out_json(j);
        if (format == "json") return kExitOk;
    }
    outf("Learners: %llu seeds (from %llu) x %llu episodes; greedy policies on %llu episodes (seed %llu) at each "
         "checkpoint, %llu at the end\n",
         static_cast<unsigned long long>(plan.seeds), static_cast<unsigned long long>(plan.seed),
         static_cast<unsigned long long>(episodes), static_cast<unsigned long long>(plan.eval_episodes),
         static_cast<unsigned long long>(plan.eval_seed), static_cast<unsigned long long>(plan.final_episodes));
    for (int set = 0; set < 2; ++set) {
        if (!need[set]) continue;
        outf("optimum (%s, solver's default grid): upper %.3f, lower %.3f (se %.3f, lookahead policy, seed %llu)\n",
             set == 0 ? "macro" : "primitive", bounds[set].upper, bounds[set].lower.mean, bounds[set].lower.se,
             static_cast<unsigned long long>(kLowerBoundSeed));
    }
    if (need[0] && need[1] && bounds[1].upper > 0 && bounds[1].lower.mean > 0) {
        outf("the macro optimum lies in [%.3f, %.3f]: %.1f to %.1f%% of the primitive optimum\n", bounds[0].lower.mean,
             bounds[0].upper, 100.0 * bounds[0].lower.mean / bounds[1].upper,
             std::min(100.0, 100.0 * bounds[0].upper / bounds[1].lower.mean));
    }
    out("\nlearning curves: mean over seeds (95% interval) at each checkpoint\n");
    // A column is as wide as its learner's name, at least as the figures.
    std::vector<int> width;
    std::string head = strf("%-20s", "episodes");
    for (std::size_t i = 0; i < plan.arms.size(); ++i) {
        width.push_back(std::max<int>(20, static_cast<int>(plan.arms[i].name.size())));
        head += strf(" %*s", width[i], plan.arms[i].name.c_str());
    }
    out(head + "\n");
    for (std::size_t c = 0; c < plan.points.size(); ++c) {
        std::string line = strf("%-20llu", static_cast<unsigned long long>(plan.points[c]));
        for (std::size_t i = 0; i < plan.arms.size(); ++i) {
            const ojson &p = js[i]["curve"][c];
            line += strf(" %*s", width[i], strf("%.2f (%5.2f) ", p["mean"].get<double>(), p["ci95"].get<double>()).c_str());
        }
        out(line + "\n");
    }
    out("\nfinal: mean over seeds of each greedy policy's mean on the final episodes\n");
    int name_width = 20;
    for (const Arm &a : plan.arms) name_width = std::max<int>(name_width, static_cast<int>(a.name.size()));
    const std::string name_format = "%-" + std::to_string(name_width) + "s";
    Table final({{"learner", "", name_format.c_str()},
                 {"mean", "", "%10.3f", kAll, " "},
                 {"se", "", "%8.3f", kAll, " "},
                 {"of the optimum", "", "%16s", kAll, " "},
                 {"vs mc", "", "%10s", kAll, " "},
                 {"p (Welch)", "", "%10s", kAll, " "}});
    for (const ojson &j : js) {
        const ojson &f = j["final"];
        std::string vs = "", p = "";
        if (j.contains("vs_mc")) {
            vs = strf("%+.2f", j["vs_mc"]["difference"].get<double>());
            p = strf("%.3g", j["vs_mc"]["p"].get<double>());
        }
        const ojson &iv = f["percent_of_optimum"];
        final.row({j["name"].get<std::string>(), f["mean"].get<double>(), f["se"].get<double>(),
                   iv.is_null() ? std::string("n/a") : strf("%.1f to %.1f%%", iv[0].get<double>(), iv[1].get<double>()),
                   vs, p});
    }
    out(final.text());
    out("(of the optimum: of the learner's own action set's optimum, from mean / upper bound to mean / lower bound)\n");
    return kExitOk;
}

}  // namespace

void register_experiment_learners(CLI::App &experiment, Action &action) {
    CLI::App *exp = &experiment;
    auto o = std::make_shared<ExperimentOptions>();
    CLI::App *sub = exp->add_subcommand(
        "learners", "Learning curves of every learner against the solver's bounds, with Welch t-tests against mc");
    add_params_option(sub, o->params);
    sub->add_option("--learners", o->learners, "Learners, comma-separated: ALGORITHM or ALGORITHM(KEY=VALUE,...) with keys actions, time, "
                    "battery, storage, difficulty, alpha, epsilon, lambda (default: " + o->learners + ")")
        ->type_name("LIST");
    sub->add_option("--actions", o->actions, "Action sets: macro, primitive or both (default: " + o->actions + ")")
        ->type_name("SET")
        ->check(OneOf({"macro", "primitive", "both"}));
    sub->add_option("--seeds", o->seeds, "Learning runs per learner, seeds SEED..SEED+K-1, 1 to 10000 (default: " +
                                             shown(o->seeds) + ")")
        ->type_name("K")
        ->transform(WholeNumber(1, 10000));
    add_seed_option(sub, o->seed, "; the first learning seed");
    add_episodes_option(sub, o->episodes, "Learning episodes of each run");
    sub->add_option("--first", o->first, "First checkpoint, in episodes (default: " + shown(o->first) + ")")
        ->type_name("N")
        ->transform(WholeNumber(1, ROVER_MAX_EPISODES));
    sub->add_option("--per-decade", o->per_decade,
                    "Checkpoints per factor of 10, 1 to 100 (default: " + shown(o->per_decade) + ")")
        ->type_name("N")
        ->transform(WholeNumber(1, 100));
    sub->add_option("--eval-episodes", o->eval_episodes,
                    "Evaluation episodes at each checkpoint (default: " + shown(o->eval_episodes) + ")")
        ->type_name("N")
        ->transform(WholeNumber(1, ROVER_MAX_EPISODES));
    sub->add_option("--final-episodes", o->final_episodes,
                    "Evaluation episodes of the final policies and of the solver's (default: " +
                        shown(o->final_episodes) + ")")
        ->type_name("N")
        ->transform(WholeNumber(2, ROVER_MAX_EPISODES));
    sub->add_option("--eval-seed", o->eval_seed,
                    "Seed of every evaluation: common random numbers (default: " + shown(o->eval_seed) + ")")
        ->type_name("S")
        ->transform(WholeNumber(0, UINT64_MAX));
    sub->add_option("--time-bins", o->time_bins,
                    "Time bins of the abstraction (x 10 importance; default: " + shown(o->time_bins) + ")")
        ->type_name("N")
        ->transform(WholeNumber(1, ROVER_MAX_BINS));
    sub->add_option("--alpha", o->alpha, "Learning rate, in (0, 1] (default: " + shown(o->alpha) + ")")
        ->type_name("X")
        ->transform(RealNumber(0.0, 1.0, true, false));
    sub->add_option("--epsilon", o->epsilon, "Exploration probability, in [0, 1] (default: " + shown(o->epsilon) + ")")
        ->type_name("X")
        ->transform(RealNumber(0.0, 1.0));
    sub->add_option("--lambda", o->lambda, "Trace decay of sarsa, in [0, 1] (default: " + shown(o->lambda) + ")")
        ->type_name("X")
        ->transform(RealNumber(0.0, 1.0));
    add_threads_option(sub, o->threads);
    add_format_option(sub, o->format, {"table", "json"});
    sub->add_option("--plot", o->plot,
                    "Also write DIR/learners.png (the learning curves) and DIR/learners.json (python3-matplotlib)")
        ->type_name("DIR")
        ->check(NonEmptyDir);
    sub->callback([o, &action] { action = [o] { return run_experiment(*o); }; });
}

}  // namespace rover_cli
