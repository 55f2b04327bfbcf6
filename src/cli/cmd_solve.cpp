// solve: the dynamic-programming solver's certified bracket on the optimal
// value (docs/solver.md): the upper bound of the grid, and the lower bound
// of its lookahead policy (or, where the lookahead does not reach, its
// stored-choice policy) simulated in the real simulator.
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/experimental.h"

#include <cmath>
#include <memory>

#include "commands.hpp"
#include "solver_handle.hpp"

namespace rover_cli {

namespace {

// The solver's defaults (rover_solver_options_init()), the action set as its name.
rover_solver_options solver_defaults() {
    rover_solver_options o;
    check(rover_solver_options_init(&o, ROVER_SOLVER_OPTIONS_VERSION), "cannot read the solver defaults");
    return o;
}

const char *actions_name(int actions) { return actions == ROVER_SOLVER_MACRO ? "macro" : "primitive"; }

// A preset's grids, for the help: "1/32 h x 0.1 Ah" per action set.
std::string preset_text(int precision) {
    std::string text;
    for (int a : {ROVER_SOLVER_MACRO, ROVER_SOLVER_PRIMITIVE}) {
        rover_solver_options o = solver_defaults();
        o.actions = a;
        check(rover_solver_options_preset(&o, precision), "cannot read the solver's preset");
        if (!text.empty()) text += ", ";
        text += std::string(actions_name(a)) + " " + strf("1/%.0f h x %g Ah", 1.0 / o.time_step, o.battery_step);
    }
    return text;
}

struct SolveOptions {
    SolveOptions() {
        const rover_solver_options d = solver_defaults();
        actions = actions_name(d.actions);
        time_step = d.time_step;
        battery_step = d.battery_step;
        threads = d.threads;
        memory_mb = d.memory_limit / 1000000u;
        belief_runs = d.belief_runs;
    }
    std::string params;
    std::string actions;
    double time_step = 0.0;
    double battery_step = 0.0;
    std::uint32_t threads = 0;
    std::uint64_t episodes = kDefaultEpisodes;
    std::uint64_t seed = kLowerBoundSeed;
    double lookahead_time_step = 0.0;     // 0: the library's default
    double lookahead_battery_step = 0.0;
    std::uint64_t memory_mb = 0;
    std::uint32_t belief_runs = 0;
    std::string precision = "default";
    bool time_step_given = false, battery_step_given = false;
    std::string out;
    std::string export_path;
    std::string format = "table";
};

int run_solve(const SolveOptions &o) {
    const std::string &actions = o.actions;
    rover_solver_options opts = solver_defaults();
    opts.actions = actions == "macro" ? ROVER_SOLVER_MACRO : ROVER_SOLVER_PRIMITIVE;
    // The preset's grid for the action set, then the steps given override it.
    check(rover_solver_options_preset(&opts, o.precision == "fine" ? ROVER_SOLVER_PRECISION_FINE
                                                                   : ROVER_SOLVER_PRECISION_DEFAULT),
          "cannot read the solver's preset");
    if (o.time_step_given) opts.time_step = o.time_step;
    if (o.battery_step_given) opts.battery_step = o.battery_step;
    opts.threads = o.threads;
    const std::uint64_t episodes = o.episodes, seed = o.seed;
    opts.memory_limit = o.memory_mb * 1000000ull;
    opts.belief_runs = o.belief_runs;
    const std::string &format = o.format;
    // Every destination is checked before the solve and the episodes.
    if (!o.out.empty()) check_writable("--out", o.out);
    if (!o.export_path.empty()) check_writable("--export", o.export_path);
    Model model = load_model(o.params);
    const bool hidden = model_param(model.get(), "hidden_difficulty") != 0.0;

    rover_solver *raw = nullptr;
    check(rover_solver_create(&raw, model.get(), &opts), "cannot create the solver");
    Solver solver(raw);
    // A policy file that cannot fit is refused now, not after the solve.
    if (!o.out.empty()) check(rover_solver_check_save(solver.get()), "cannot save the policy of this grid");
    if (!o.export_path.empty()) {
        check(rover_solver_export(solver.get(), o.export_path.c_str()), "cannot export the MDP");
    }
    if (o.lookahead_time_step != 0.0 || o.lookahead_battery_step != 0.0) {
        check(rover_solver_set_lookahead(solver.get(), o.lookahead_time_step, o.lookahead_battery_step),
              "cannot set the lookahead's steps");
    }
    {
        ProgressMeter meter("solving (share of the time slices)", 1.0);
        check(rover_solver_run(solver.get(), progress_enabled() ? solver_progress : nullptr, &meter), "the solve failed");
    }
    double upper = 0, seconds = 0;
    uint64_t memory = 0;
    uint32_t dims[4] = {0, 0, 0, 0};
    check(rover_solver_upper(solver.get(), &upper), "cannot read the bound");
    check(rover_solver_stats(solver.get(), &seconds, &memory), "cannot read the solver");
    check(rover_solver_grid(solver.get(), dims), "cannot read the grid");
    progress_line(strf("the lookahead's value pass, then %llu episodes of the policy", static_cast<unsigned long long>(episodes)));
    rover_summary lower{};
    check(rover_solver_lower(solver.get(), episodes, seed, opts.threads, &lower), "cannot simulate the policy");
    progress_done();
    // Where the lookahead does not cover the model the lower bound is the stored choice's.
    double la_seconds = 0.0, la_steps[2] = {0.0, 0.0};
    uint64_t la_bytes = 0;
    const bool lookahead = rover_solver_lookahead_stats(solver.get(), &la_seconds, &la_bytes, la_steps) == ROVER_OK;
    if (!o.out.empty()) {
        rover_policy *praw = nullptr;
        check(rover_solver_policy(solver.get(), &praw), "cannot get the policy");
        Policy policy(praw);
        check(rover_policy_save(policy.get(), model.get(), o.out.c_str()), "cannot save the policy");
    }
    const double gap = upper - lower.mean;
    if (format == "json") {
        ojson lo = summary_json(lower);
        lo["episodes"] = lower.episodes;
        lo["seed"] = seed;
        lo["policy"] = lookahead ? "lookahead" : "stored-choice";
        Record r;
        r.add("actions", actions)
            .add("params", o.params.empty() ? Cell() : Cell(o.params))
            .add("model_fingerprint", model_fingerprint_hex(model.get()))
            .add_json("grid", Record()
                                  .add("time_step", opts.time_step)
                                  .add("battery_step", opts.battery_step)
                                  .add("time_cells", dims[0])
                                  .add("battery_cells", dims[1])
                                  .add("storage_levels", dims[2])
                                  .json())
            .add("upper", upper);
        // Only a hidden difficulty's solve has the cap: other outputs stay as they were.
        if (hidden) r.add("belief_runs", opts.belief_runs);
        r.add_json("lower", lo)
            .add("gap", gap)
            .add("gap_fraction", upper > 0 ? gap / upper : 0.0)
            .add("seconds", seconds)
            .add("memory_bytes", memory);
        if (lookahead) {
            r.add_json("lookahead", Record()
                                        .add("time_step", la_steps[0])
                                        .add("battery_step", la_steps[1])
                                        .add("seconds", la_seconds)
                                        .add("memory_bytes", la_bytes)
                                        .json());
        } else {
            r.add("lookahead", Cell());
        }
        r.add("threads", opts.threads)
            .add("out", o.out.empty() ? Cell() : Cell(o.out))
            .add("export", o.export_path.empty() ? Cell() : Cell(o.export_path));
        out_json(r.json());
    } else {
        outf("Solver of the %s action set on the %s (fingerprint %s)\n",
             actions == "macro" ? "macro (leave/investigate on arrival)" : "primitive (four actions)",
             o.params.empty() ? "built-in defaults" : ("'" + o.params + "'").c_str(),
             model_fingerprint_hex(model.get()).c_str());
        outf("grid: time step %g h x battery step %g Ah: %u x %u cells x %u storage levels\n", opts.time_step,
             opts.battery_step, dims[0], dims[1], dims[2]);
        outf("upper bound (certified)     %10.3f\n", upper);
        outf("lower bound (%s) %10.3f  se %.3f  (%llu episodes, seed %llu)\n",
             lookahead ? "lookahead policy" : "stored choice   ", lower.mean, lower.se,
             static_cast<unsigned long long>(lower.episodes), static_cast<unsigned long long>(seed));
        outf("gap                         %10.3f  (%.2f%% of the upper bound)\n", gap, upper > 0 ? 100.0 * gap / upper : 0.0);
        outf("solve time %.2f s, memory %.1f MB\n", seconds, static_cast<double>(memory) / 1e6);
        if (lookahead) {
            outf("lookahead's value pass: %g h x %g Ah nodes, %.2f s, %.1f MB\n", la_steps[0], la_steps[1], la_seconds,
                 static_cast<double>(la_bytes) / 1e6);
        }
        if (!o.out.empty()) outf("policy saved to '%s'\n", o.out.c_str());
        if (!o.export_path.empty()) outf("optimistic MDP exported to '%s'\n", o.export_path.c_str());
    }
    return kExitOk;
}

}  // namespace

void register_solve(CLI::App &app, Action &action) {
    auto o = std::make_shared<SolveOptions>();
    CLI::App *sub = app.add_subcommand("solve", "Solve the full model on a grid: certified upper bound, greedy policy, lower bound");
    sub->add_option("--actions", o->actions, "Action set: macro|primitive (default: " + o->actions + ")")
        ->type_name("SET")
        ->check(OneOf({"macro", "primitive"}));
    sub->add_option("--precision", o->precision,
                    "Grid preset: default|fine (default: " + preset_text(ROVER_SOLVER_PRECISION_DEFAULT) +
                        "; fine: " + preset_text(ROVER_SOLVER_PRECISION_FINE) +
                        "); --time-step and --battery-step override it")
        ->type_name("PRESET")
        ->check(OneOf({"default", "fine"}));
    CLI::Option *ts = sub->add_option("--time-step", o->time_step,
                                      "Time cell width in hours, positive (default: the preset's)")
        ->type_name("H")
        ->transform(RealNumber(0.0, HUGE_VAL, true, false));
    CLI::Option *bs = sub->add_option("--battery-step", o->battery_step,
                                      "Battery cell width in Ah, positive (default: the preset's)")
        ->type_name("A")
        ->transform(RealNumber(0.0, HUGE_VAL, true, false));
    sub->add_option("--belief-runs", o->belief_runs,
                    "With hidden_difficulty: the failed spectrometer runs the belief counts before the bound reveals "
                    "the difficulty, 1 to 64 (default: " + std::to_string(o->belief_runs) + "; docs/solver.md)")
        ->type_name("N")
        ->transform(WholeNumber(1, 64));
    add_threads_option(sub, o->threads);
    add_episodes_option(sub, o->episodes, "Episodes simulated for the lower bound");
    add_seed_option(sub, o->seed, " of the lower bound's episodes (its default is reserved for the lower bound: docs/solver.md)");
    sub->add_option("--lookahead-time-step", o->lookahead_time_step,
                    "Node spacing in hours of the lookahead policy's value pass, at most the shortest duration "
                    "(default 0: 1/32 macro, 0.01 primitive, or --time-step if longer)")
        ->type_name("H")
        ->transform(RealNumber(0.0, HUGE_VAL, false, false));
    sub->add_option("--lookahead-battery-step", o->lookahead_battery_step,
                    "Node spacing in Ah of the lookahead policy's value pass (default 0: 0.1 macro, 0.05 primitive, or "
                    "--battery-step if longer)")
        ->type_name("A")
        ->transform(RealNumber(0.0, HUGE_VAL, false, false));
    sub->add_option("--memory-limit", o->memory_mb,
                    "Refuse a grid whose estimate exceeds this many MB (default: " + shown(o->memory_mb) + ")")
        ->type_name("MB")
        ->transform(WholeNumber(1, 1000000));
    sub->add_option("--out", o->out, "Save the greedy policy to FILE (a solver-policy file)")
        ->type_name("FILE")
        ->check(NonEmptyFile);
    sub->add_option("--export", o->export_path,
                    "Write the grid's optimistic MDP as sparse text (primitive set, coarse grids; docs/solver.md)")
        ->type_name("FILE")
        ->check(NonEmptyFile);
    add_params_option(sub, o->params);
    add_format_option(sub, o->format, {"table", "json"});
    sub->callback([o, ts, bs, &action] {
        o->time_step_given = ts->count() > 0;
        o->battery_step_given = bs->count() > 0;
        action = [o] { return run_solve(*o); };
    });
}

}  // namespace rover_cli
