// experiment variants: the value of choice and the value of information
// (docs/variants.md). Over candidate_sites K x {difficulty observed, hidden}:
// the best threshold policy, the paper's Monte Carlo learner, and the
// solver's bracket (macro action set) in every cell the solver covers.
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

struct VariantsOptions {
    std::string params;
    std::string candidates = "1,2,4";  // a list: checked item by item (an empty item is an error)
    std::vector<int> ks;               // --candidates, read while the command line is parsed
    std::uint64_t episodes = kDefaultEpisodes;
    std::uint64_t learn_episodes = 1000000;
    std::uint64_t seed = kDefaultSeed;
    std::uint32_t threads = 0;
    // The experiment's solver grid, finer than the solver's default
    // (docs/variants.md states it).
    double time_step = 0.015625;
    double battery_step = 0.05;
    bool no_solver = false;
    std::string format = "table";
    std::string plot;  // --plot DIR
};

struct VariantCell {
    int k = 1;
    bool hidden = false;
    int best_threshold = 0;
    rover_summary threshold{};  // the best threshold, re-evaluated on fresh episodes
    std::vector<int> learned_thresholds;
    rover_summary learner{};
    rover_summary primitive{};  // the primitive-action learner (kPrimitiveLearner)
    bool solved = false;
    std::string not_solved;  // why the solver does not cover the cell (its message)
    double upper = 0;
    rover_summary lower{};
    bool lookahead = false;  // the lower bound is the lookahead policy's (else the stored choice's)
};

// The evaluation of the chosen policies uses other episodes than the choice
// of the threshold, so that the best threshold's figure is not biased upwards
// by the selection.
constexpr std::uint64_t kFreshSeedOffset = 1000003;

// The best learner of `experiment learners` at its budget (docs/learners.md):
// first-visit Monte Carlo over the primitive actions with the battery in the
// abstraction and epsilon 0.1, here with the difficulty bins too (the
// indication when it is hidden), as the paper's learner of this experiment.
const char *const kPrimitiveLearner = "mc-primitive(time=12,battery=4,difficulty=3,epsilon=0.1)";

VariantCell run_cell(const VariantsOptions &o, int k, bool hidden, std::uint64_t episodes, std::uint64_t learn_episodes,
              std::uint64_t seed, std::uint32_t threads, double time_step, double battery_step, ProgressMeter &meter,
              double cells_done) {
    Model model = load_model(o.params);
    check(rover_model_set(model.get(), "candidate_sites", k), "cannot set candidate_sites");
    check(rover_model_set(model.get(), "hidden_difficulty", hidden ? 1 : 0), "cannot set hidden_difficulty");
    const std::uint64_t fresh = seed + kFreshSeedOffset;
    const std::string label = strf("K = %d, difficulty %s", k, hidden ? "hidden" : "observed");
    VariantCell c;
    c.k = k;
    c.hidden = hidden;
    double best = -HUGE_VAL;
    for (int t = 0; t <= 9; ++t) {
        meter.update(cells_done, label + strf(": threshold %d", t));
        Policy p = make_threshold_policy(t);
        rover_summary s = evaluate(model.get(), p.get(), episodes, seed + static_cast<std::uint64_t>(t), threads);
        if (s.mean > best) {
            best = s.mean;
            c.best_threshold = t;
        }
    }
    Policy chosen = make_threshold_policy(c.best_threshold);
    c.threshold = evaluate(model.get(), chosen.get(), episodes, fresh, threads);

    // The paper's learner over time bins x importance, with the difficulty
    // bins too: the observed difficulty, or with hidden_difficulty the
    // indication, which on arrival carries the whole belief (docs/model.md).
    meter.update(cells_done, label + ": learning");
    LearnSettings ls;
    ls.episodes = learn_episodes;
    ls.seed = seed;
    ls.difficulty_bins = 3;
    Learner learner = learn(model.get(), ls, nullptr, 0);
    rover_policy *raw = nullptr;
    check(rover_learner_policy(learner.get(), &raw), "cannot read the learned policy");
    Policy learned(raw);
    c.learned_thresholds = policy_thresholds(learned.get());
    c.learner = evaluate(model.get(), learned.get(), episodes, fresh, threads);

    meter.update(cells_done, label + ": learning over the primitive actions");
    LearnSettings ps = ls;
    ps.actions = ROVER_ACTIONS_PRIMITIVE;
    ps.time_bins = 12;
    ps.battery_bins = 4;
    ps.epsilon = 0.1;
    Learner prim = learn(model.get(), ps, nullptr, 0);
    rover_policy *praw = nullptr;
    check(rover_learner_policy(prim.get(), &praw), "cannot read the learned policy");
    Policy prim_policy(praw);
    c.primitive = evaluate(model.get(), prim_policy.get(), episodes, fresh, threads);

    if (!o.no_solver) {
        meter.update(cells_done, label + ": solving");
        rover_solver_options opts = ROVER_SOLVER_OPTIONS_INIT;
        opts.actions = ROVER_SOLVER_MACRO;
        opts.time_step = time_step;
        opts.battery_step = battery_step;
        opts.threads = threads;
        rover_solver *sraw = nullptr;
        // A model the solver does not cover (a spectrometer run limit from
        // --params, for the macro set) leaves the cell without a bracket; any
        // other failure is an error.
        const int rc = rover_solver_create(&sraw, model.get(), &opts);
        const std::string why = rc == ROVER_OK ? "" : rover_last_error();
        if (rc == ROVER_E_INVALID_ARGUMENT && why.find("solver needs") != std::string::npos) {
            c.not_solved = why;
            return c;
        }
        check(rc, "cannot create the solver");
        Solver solver(sraw);
        check(rover_solver_run(solver.get(), nullptr, nullptr), "the solve failed");
        check(rover_solver_upper(solver.get(), &c.upper), "cannot read the bound");
        // On the seed reserved for lower bounds, which no policy of the table is evaluated on.
        check(rover_solver_lower(solver.get(), episodes, kLowerBoundSeed, threads, &c.lower), "cannot simulate the policy");
        c.lookahead = rover_solver_lookahead_stats(solver.get(), nullptr, nullptr, nullptr) == ROVER_OK;
        c.solved = true;
    }
    return c;
}

// The best of the policies found: a lower bound on the variant's optimum
// (up to its standard error).
const rover_summary &best_found(const VariantCell &c) {
    const rover_summary *b = &c.threshold;
    if (c.learner.mean > b->mean) b = &c.learner;
    if (c.solved && c.lower.mean > b->mean) b = &c.lower;
    return *b;
}

// Where a mean lies as a share of the cell's optimum, which lies in [the
// best policy found, the upper bound]: mean / upper to mean / found (null
// without an upper bound).
ojson share_of_optimum(double mean, const VariantCell &c, double upper) {
    const double found = best_found(c).mean;
    if (std::isnan(upper) || !(upper > 0) || !(found > 0)) return nullptr;
    return ojson::array({mean / upper, mean / found});
}

ojson summary_with_episodes(const rover_summary &s) {
    ojson j = summary_json(s);
    j["episodes"] = s.episodes;
    return j;
}

// A certified upper bound on a cell's optimum, if one is known: the cell's
// own solve, or for a hidden cell the observed cell's with the same K, since
// hiding the difficulty cannot raise the optimum (an observing rover can
// draw the indication itself and ignore the rest). NaN when none is known.
double upper_of(const VariantCell &c, const std::vector<VariantCell> &cells) {
    if (c.solved) return c.upper;
    for (const VariantCell &s : cells) {
        if (s.solved && s.k == c.k && c.hidden && !s.hidden) return s.upper;
    }
    return NAN;
}

// The difference of the optima of a and b, where a's optimum is known to be
// at least b's (more candidates, or the difficulty observed): the
// difference of the best policies found, and its bounds, lower
// max(0, found(a) - upper(b)), upper upper(a) - found(b) (null when a bound
// is not known); the found values are Monte Carlo estimates, with their se.
ojson difference_json(const VariantCell &a, const VariantCell &b, const std::vector<VariantCell> &cells) {
    const rover_summary &x = best_found(a), &y = best_found(b);
    ojson j;
    j["difference"] = x.mean - y.mean;
    j["se"] = std::hypot(x.se, y.se);
    const double ub = upper_of(b, cells), ua = upper_of(a, cells);
    j["lower_bound"] = std::isnan(ub) ? 0.0 : std::max(0.0, x.mean - ub);
    j["upper_bound"] = std::isnan(ua) ? ojson(nullptr) : ojson(ua - y.mean);
    return j;
}

std::string bounds_text(const ojson &d) {
    const double lo = d["lower_bound"].get<double>();
    if (d["upper_bound"].is_null()) return strf("[%.2f, unknown]", lo);
    return strf("[%.2f, %.2f]", lo, d["upper_bound"].get<double>());
}

int run_variants(const VariantsOptions &o) {
    const std::vector<int> &ks = o.ks;
    const std::uint64_t episodes = o.episodes;
    const std::uint64_t learn_episodes = o.learn_episodes;
    const std::uint64_t seed = o.seed;
    const std::uint32_t threads = o.threads;
    const double time_step = o.time_step;
    const double battery_step = o.battery_step;
    const std::string &format = o.format;
    Model base = load_model(o.params);  // refuses a bad file before any work
    const std::string script = o.plot.empty() ? "" : plot_script("ROVER_MDP_EXPERIMENT_PLOT", ROVER_CLI_EXPERIMENT_PLOT);
    if (!o.plot.empty()) check_plot_dir(o.plot, "variants");

    std::vector<VariantCell> cells;
    ProgressMeter meter("experiment variants", 2.0 * static_cast<double>(ks.size()), "cells");
    for (int k : ks) {
        for (bool hidden : {false, true}) {
            cells.push_back(run_cell(o, k, hidden, episodes, learn_episodes, seed, threads, time_step, battery_step,
                                     meter, static_cast<double>(cells.size())));
        }
    }
    meter.finish();
    auto find = [&](int k, bool hidden) -> const VariantCell & {
        for (const VariantCell &c : cells) {
            if (c.k == k && c.hidden == hidden) return c;
        }
        return cells.front();
    };

    if (format == "json" || !o.plot.empty()) {
        ojson j;
        j["params"] = o.params.empty() ? ojson(nullptr) : ojson(o.params);
        j["model_fingerprint"] = model_fingerprint_hex(base.get());
        j["episodes"] = episodes;
        j["learn_episodes"] = learn_episodes;
        j["seed"] = seed;
        j["evaluation_seed"] = seed + kFreshSeedOffset;
        ojson rows = ojson::array();
        for (const VariantCell &c : cells) {
            ojson r;
            r["candidate_sites"] = c.k;
            r["difficulty"] = c.hidden ? "hidden" : "observed";
            ojson t = summary_with_episodes(c.threshold);
            t["threshold"] = c.best_threshold;
            r["best_threshold"] = t;
            ojson l = summary_with_episodes(c.learner);
            l["thresholds_per_time_bin"] = c.learned_thresholds;
            r["mc_learner"] = l;
            ojson pl = summary_with_episodes(c.primitive);
            pl["learner"] = kPrimitiveLearner;
            r["primitive_learner"] = pl;
            const double up = upper_of(c, cells);
            r["best_threshold"]["fraction_of_optimum"] = share_of_optimum(c.threshold.mean, c, up);
            r["mc_learner"]["fraction_of_optimum"] = share_of_optimum(c.learner.mean, c, up);
            if (c.solved) {
                ojson lo = summary_with_episodes(c.lower);
                lo["seed"] = kLowerBoundSeed;
                lo["policy"] = c.lookahead ? "lookahead" : "stored-choice";
                r["solver"] = {{"upper", c.upper}, {"lower", lo}, {"time_step", time_step}, {"battery_step", battery_step}};
            } else {
                r["solver"] = nullptr;
                if (!c.not_solved.empty()) r["solver_refused"] = c.not_solved;
            }
            rows.push_back(r);
        }
        j["cells"] = rows;
        ojson choice = ojson::array(), information = ojson::array();
        for (int k : ks) {
            for (bool hidden : {false, true}) {
                if (k != ks.front()) {
                    ojson d = difference_json(find(k, hidden), find(ks.front(), hidden), cells);
                    d["candidate_sites"] = k;
                    d["against"] = ks.front();
                    d["difficulty"] = hidden ? "hidden" : "observed";
                    choice.push_back(d);
                }
            }
            ojson d = difference_json(find(k, false), find(k, true), cells);
            d["candidate_sites"] = k;
            information.push_back(d);
        }
        j["value_of_choice"] = choice;
        j["value_of_information"] = information;
        // The plot reads the JSON document (saved beside it), whatever the
        // format; it runs first, so that a failed plot prints nothing.
        if (!o.plot.empty()) plot_experiment(script, o.plot, "variants", j);
        if (format == "json") out_json(j);
        if (format == "json") return kExitOk;
    }

    outf("Model variants on the %s (fingerprint %s): %llu evaluation episodes (seed %llu), learner %llu episodes\n",
         o.params.empty() ? "built-in defaults" : ("'" + o.params + "'").c_str(), model_fingerprint_hex(base.get()).c_str(),
         static_cast<unsigned long long>(episodes), static_cast<unsigned long long>(seed + kFreshSeedOffset),
         static_cast<unsigned long long>(learn_episodes));
    out("\n");
    Table table({{"K", "", "%3d"},
                 {"difficulty", "", "%-10s", kAll, "  "},
                 {"threshold", "best", "%-4s", kAll, "  "},
                 {"threshold_mean", "mean", "%8.2f", kAll, " "},
                 {"threshold_se", "se", "%6.2f", kAll, " "},
                 {"learner_mean", "MC learner", "%10.2f", kAll, "   "},
                 {"learner_se", "se", "%6.2f", kAll, " "},
                 {"primitive_mean", "prim. learner", "%13.2f", kAll, "   "},
                 {"primitive_se", "se", "%6.2f", kAll, " "},
                 {"solver bracket", "", "%-s", kAll, "    "}});
    for (const VariantCell &c : cells) {
        std::string solver = o.no_solver ? "(--no-solver)" : "(not covered by the solver)";
        if (c.solved) solver = strf("[%.2f (%.2f), %.2f]", c.lower.mean, c.lower.se, c.upper);
        if (!c.solved && !std::isnan(upper_of(c, cells))) {
            solver = strf("[%.2f, %.2f] (found; observed upper)", best_found(c).mean, upper_of(c, cells));
        }
        table.row({c.k, c.hidden ? "hidden" : "observed", strf("k=%d", c.best_threshold), c.threshold.mean,
                   c.threshold.se, c.learner.mean, c.learner.se, c.primitive.mean, c.primitive.se, solver});
    }
    out(table.text());
    out("each policy as a share of its cell's optimum (mean / upper bound to mean / best policy found):\n");
    for (const VariantCell &c : cells) {
        const double up = upper_of(c, cells);
        const ojson t = share_of_optimum(c.threshold.mean, c, up), l = share_of_optimum(c.learner.mean, c, up);
        if (t.is_null()) continue;
        outf("  K=%d, difficulty %-8s  best threshold %.1f to %.1f%%, MC learner %.1f to %.1f%%%s\n", c.k,
             c.hidden ? "hidden" : "observed", 100.0 * t[0].get<double>(), 100.0 * t[1].get<double>(),
             100.0 * l[0].get<double>(), 100.0 * l[1].get<double>(),
             c.solved ? (c.lookahead ? "" : " (solver's lower bound: stored choice)") : "");
    }
    outf("(prim. learner: %s, %llu episodes, the default candidate; not in the bounds below, which are\n"
         "the two-action view's)\n",
         kPrimitiveLearner, static_cast<unsigned long long>(learn_episodes));
    outf("\nvalue of choice (best policy found with K candidates minus with %d):\n", ks.front());
    for (int k : ks) {
        if (k == ks.front()) continue;
        for (bool hidden : {false, true}) {
            ojson d = difference_json(find(k, hidden), find(ks.front(), hidden), cells);
            outf("  K=%d, difficulty %-8s  %+8.2f (se %.2f)  bounds %s\n", k, hidden ? "hidden" : "observed",
                 d["difference"].get<double>(), d["se"].get<double>(), bounds_text(d).c_str());
        }
    }
    outf("value of information (observed minus hidden difficulty, best policy found):\n");
    for (int k : ks) {
        ojson d = difference_json(find(k, false), find(k, true), cells);
        outf("  K=%d  %+8.2f (se %.2f)  bounds %s\n", k, d["difference"].get<double>(), d["se"].get<double>(),
             bounds_text(d).c_str());
    }
    outf("bounds: [found(a) - upper(b), upper(a) - found(b)], at least 0 (more candidates and more information\n"
         "cannot lower the optimum); certified by the solver's upper bounds up to the Monte Carlo error of the\n"
         "policies found (docs/variants.md)\n");
    return kExitOk;
}

}  // namespace

void register_experiment_variants(CLI::App &experiment, Action &action) {
    auto o = std::make_shared<VariantsOptions>();
    CLI::App *sub = experiment.add_subcommand(
        "variants", "The value of choice and of information: candidate sites K x difficulty observed/hidden");
    sub->add_option("--candidates", o->candidates,
                    "Numbers of candidate sites, comma-separated, 1 to " + std::to_string(ROVER_MAX_CANDIDATES) +
                        " (default: " + o->candidates + ")")
        ->type_name("LIST");
    add_episodes_option(sub, o->episodes, "Evaluation episodes per policy and threshold");
    sub->add_option("--learn-episodes", o->learn_episodes,
                    "Learning episodes of the MC learner (default: " + shown(o->learn_episodes) + ")")
        ->type_name("N")
        ->transform(WholeNumber(1, ROVER_MAX_EPISODES));
    add_seed_option(sub, o->seed, "; evaluations use seed + 1000003");
    add_threads_option(sub, o->threads);
    sub->add_option("--time-step", o->time_step, "Solver time cell in hours (default: " + shown(o->time_step) + ")")
        ->type_name("H")
        ->transform(RealNumber(0.0, HUGE_VAL, true, false));
    sub->add_option("--battery-step", o->battery_step,
                    "Solver battery cell in Ah (default: " + shown(o->battery_step) + ")")
        ->type_name("A")
        ->transform(RealNumber(0.0, HUGE_VAL, true, false));
    sub->add_flag("--no-solver", o->no_solver, "Do not run the solver");
    add_params_option(sub, o->params);
    add_format_option(sub, o->format, {"table", "json"});
    sub->add_option("--plot", o->plot,
                    "Also write DIR/variants.png (each cell's policies and bracket) and DIR/variants.json "
                    "(python3-matplotlib)")
        ->type_name("DIR")
        ->check(NonEmptyDir);
    sub->callback([o, &action] {
        o->ks.clear();
        for (const std::string &item : split_list(o->candidates)) {
            std::uint64_t k = 0;
            const std::string problem = uint_problem(item, 1, ROVER_MAX_CANDIDATES, k);
            if (!problem.empty()) throw CLI::ValidationError("--candidates", problem);
            if (std::find(o->ks.begin(), o->ks.end(), static_cast<int>(k)) != o->ks.end()) {
                throw CLI::ValidationError("--candidates", name(item) + " is given twice (each number of candidate sites once)");
            }
            o->ks.push_back(static_cast<int>(k));
        }
        action = [o] { return run_variants(*o); };
    });
}

}  // namespace rover_cli
