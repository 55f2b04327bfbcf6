// policy show, params show, params validate: inspecting files.
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/experimental.h"

#include <memory>

#include "commands.hpp"

namespace rover_cli {

namespace {

// --- policy show ------------------------------------------------------------

struct PolicyShowOptions {
    std::string file;
    std::string params;
    std::string format = "table";
    bool allow_mismatch = false;
};

int run_policy_show(const PolicyShowOptions &o) {
    const std::string &format = o.format;
    Model model = load_model(o.params);
    Policy policy = load_policy_file(model.get(), o.file, o.allow_mismatch);
    int kind = 0;
    check(rover_policy_kind_get(policy.get(), &kind), "cannot read the policy");
    if (kind == ROVER_POLICY_SOLVER) {
        // A solver policy decides from the full state: its grid and bound describe it.
        double steps[2] = {0, 0}, upper = 0;
        uint32_t dims[4] = {0, 0, 0, 0};
        int set = 0;
        check(rover_policy_solver_grid(policy.get(), steps, dims, &upper), "cannot read the policy");
        check(rover_policy_action_set(policy.get(), &set), "cannot read the policy");
        const char *actions = set == ROVER_SOLVER_PRIMITIVE ? "primitive" : "macro";
        if (format == "json") {
            ojson j;
            j["file"] = o.file;
            j["kind"] = "solver";
            j["actions"] = actions;
            j["grid"] = {{"time_step", steps[0]}, {"battery_step", steps[1]}, {"time_cells", dims[0]},
                         {"battery_cells", dims[1]}, {"storage_levels", dims[2]}, {"locals", dims[3]}};
            j["upper"] = upper;
            out_json(j);
        } else {
            outf("%s: solver policy (%s actions), decided from the full state\n", o.file.c_str(), actions);
            outf("grid: time step %g h x battery step %g Ah: %u x %u cells x %u storage levels x %u local states\n",
                 steps[0], steps[1], dims[0], dims[1], dims[2], dims[3]);
            outf("certified upper bound of the solve: %.3f\n", upper);
        }
        return kExitOk;
    }
#ifdef ROVER_POLICY_TABULAR_PRIMITIVE
    if (kind == ROVER_POLICY_TABULAR_PRIMITIVE) {
        // A primitive-action learner's policy: an action per learner state, no thresholds.
        rover_abstraction *araw = nullptr;
        check(rover_policy_abstraction(policy.get(), &araw), "cannot read the policy");
        Abstraction abstraction(araw);
        size_t states = 0;
        check(rover_abstraction_state_count(abstraction.get(), &states), "cannot read the policy");
        if (format == "json") {
            ojson j;
            j["file"] = o.file;
            j["kind"] = "tabular-primitive";
            j["actions"] = "primitive";
            j["abstract_states"] = states;
            j["states"] = states * 6;
            out_json(j);
        } else {
            outf("%s: primitive-action tabular policy over %zu abstract states x 6 (pictures, spectrometer) = %zu "
                 "states; it has no investigate thresholds\n",
                 o.file.c_str(), states, states * 6);
        }
        return kExitOk;
    }
#endif
    std::vector<int> th = policy_thresholds(policy.get());

    // A learner file also loads as a learner: report its settings.
    rover_learner *lraw = nullptr;
    Learner learner;
    if (rover_learner_load(&lraw, model.get(), o.file.c_str(), o.allow_mismatch ? ROVER_LOAD_ALLOW_MODEL_MISMATCH : 0u) ==
        ROVER_OK) {
        learner.reset(lraw);
    }

    if (kind == ROVER_POLICY_THRESHOLD) {
        if (format == "json") {
            ojson j;
            j["file"] = name(o.file);
            j["kind"] = "threshold";
            j["threshold"] = th.at(0);
            j["thresholds_per_time_bin"] = th;
            out_json(j);
        } else {
            outf("%s: threshold policy: investigate iff importance >= %d\n", name(o.file).c_str(), th.at(0));
        }
        return kExitOk;
    }

    rover_abstraction *araw = nullptr;
    check(rover_policy_abstraction(policy.get(), &araw), "cannot read the policy's abstraction");
    Abstraction abstraction(araw);
    uint32_t bins[4] = {0, 0, 0, 0};
    check(rover_abstraction_bins(abstraction.get(), bins), "cannot read the abstraction");
    std::size_t states = 0;
    check(rover_abstraction_state_count(abstraction.get(), &states), "cannot read the abstraction");
    std::vector<int32_t> table(states);
    check(rover_policy_table(policy.get(), table.data(), table.size()), "cannot read the policy table");
    const uint32_t T = bins[0], B = bins[1], S = bins[2], D = bins[3];
    auto index = [&](uint32_t t, uint32_t b, uint32_t s, uint32_t d, int i) {
        return ((((static_cast<std::size_t>(t) * B + b) * S + s) * D + d) * ROVER_IMPORTANCE_LEVELS) +
               static_cast<std::size_t>(i);
    };
    const double day = model_param(model.get(), "day_length");

    if (format == "json") {
        ojson j;
        j["file"] = name(o.file);
        j["kind"] = "tabular";
        j["time_bins"] = T;
        j["battery_bins"] = B;
        j["storage_bins"] = S;
        j["difficulty_bins"] = D;
        j["states"] = states;
        j["choices"] = table;
        if (B == 1 && S == 1 && D == 1) {
            ojson grid = ojson::array();
            for (uint32_t t = 0; t < T; ++t) {
                ojson row = ojson::array();
                for (int i = 0; i < ROVER_IMPORTANCE_LEVELS; ++i) row.push_back(table[index(t, 0, 0, 0, i)]);
                grid.push_back(row);
            }
            j["grid"] = grid;
        }
        j["thresholds_per_time_bin"] = th;
        if (learner) {
            uint64_t episodes = 0;
            double alpha = 0, epsilon = 0;
            check(rover_learner_episodes(learner.get(), &episodes), "cannot read the learner");
            check(rover_learner_get(learner.get(), "alpha", &alpha), "cannot read the learner");
            check(rover_learner_get(learner.get(), "epsilon", &epsilon), "cannot read the learner");
            j["learner"] = {{"episodes", episodes}, {"alpha", alpha}, {"epsilon", epsilon}};
        }
        out_json(j);
        return kExitOk;
    }

    outf("%s: tabular policy over %zu abstract states (%u time x %u battery x %u storage x %u difficulty bins x %d "
         "importance)\n",
         name(o.file).c_str(), states, T, B, S, D, ROVER_IMPORTANCE_LEVELS);
    if (learner) {
        uint64_t episodes = 0;
        double alpha = 0, epsilon = 0;
        check(rover_learner_episodes(learner.get(), &episodes), "cannot read the learner");
        check(rover_learner_get(learner.get(), "alpha", &alpha), "cannot read the learner");
        check(rover_learner_get(learner.get(), "epsilon", &epsilon), "cannot read the learner");
        outf("learner file: %llu learning episodes, alpha %g, epsilon %g; the greedy policy is shown\n",
             static_cast<unsigned long long>(episodes), alpha, epsilon);
    }
    outf("I = investigate, . = leave; time bin 0 is the start of the day\n");
    std::vector<Column> grid_columns{{"time_bin", "time bin", "%-8u"}, {"elapsed", "elapsed (h)", "%-15s"}};
    for (int i = 0; i < ROVER_IMPORTANCE_LEVELS; ++i) {
        grid_columns.push_back({std::to_string(i), "", "%s", kAll, i == 0 ? "  " : ""});
    }
    grid_columns.push_back({"threshold", "", "%d", kAll, "   "});
    bool irregular = false;
    for (uint32_t b = 0; b < B; ++b) {
        for (uint32_t s = 0; s < S; ++s) {
            for (uint32_t d = 0; d < D; ++d) {
                out("\n");
                if (B > 1 || S > 1 || D > 1) outf("battery bin %u, storage bin %u, difficulty bin %u\n", b, s, d);
                // The heading spans two lines (the importance axis over its
                // columns), so the grid prints it and the table its rows.
                outf("%-8s %-15s  importance %-10s %s\n", "time bin", "elapsed (h)", "", "threshold");
                outf("%-8s %-15s ", "", "");
                for (int i = 0; i < ROVER_IMPORTANCE_LEVELS; ++i) outf(" %d", i);
                out("\n");
                Table grid(grid_columns);
                for (uint32_t t = 0; t < T; ++t) {
                    std::vector<Cell> cells{t, strf("%.3g-%.3g", day * t / T, day * (t + 1) / T)};
                    int lowest = ROVER_IMPORTANCE_LEVELS;
                    bool monotone = true;
                    for (int i = 0; i < ROVER_IMPORTANCE_LEVELS; ++i) {
                        bool inv = table[index(t, b, s, d, i)] == ROVER_CHOICE_INVESTIGATE;
                        if (inv && lowest == ROVER_IMPORTANCE_LEVELS) lowest = i;
                        if (!inv && lowest != ROVER_IMPORTANCE_LEVELS) monotone = false;
                        cells.emplace_back(inv ? "I" : ".");
                    }
                    cells.emplace_back(lowest);
                    grid.row(std::move(cells), monotone ? "" : " *");
                    if (!monotone) irregular = true;
                }
                out(grid.text(" ", false));
            }
        }
    }
    if (irregular) out("* not a threshold rule in this row: some importance above the threshold is left\n");
    outf("\nthresholds per time bin (lowest importance investigated; 10 = none): %s\n", join(th).c_str());
    return kExitOk;
}

// --- params -----------------------------------------------------------------

struct ParamsShowOptions {
    std::string file;
    std::string format = "json";
};

struct ParamsValidateOptions {
    std::string file;
};

int run_params_show(const ParamsShowOptions &o) {
    const std::string &format = o.format;
    Model model = load_model(o.file);
    if (format == "json") {
        std::size_t needed = 0;
        check(rover_model_to_json(model.get(), nullptr, 0, &needed), "cannot serialise the model");
        std::string buf(needed, '\0');
        check(rover_model_to_json(model.get(), buf.data(), buf.size(), &needed), "cannot serialise the model");
        buf.resize(buf.find('\0') == std::string::npos ? buf.size() : buf.find('\0'));
        if (buf.empty() || buf.back() != '\n') buf += '\n';
        out(buf);
        return kExitOk;
    }
    outf("%s (fingerprint %s)\n", o.file.empty() ? "built-in defaults" : quoted(o.file).c_str(),
         model_fingerprint_hex(model.get()).c_str());
    Table table({{"parameter", "", "%-36s"},
                 {"value", "", "%14.6g"},
                 {"unit", "", "%-5s", kAll, "  "},
                 {"range", "allowed range", "%s"}});
    const std::size_t n = rover_model_param_count();
    for (std::size_t i = 0; i < n; ++i) {
        const char *name = nullptr, *unit = nullptr;
        double lo = 0, hi = 0;
        int integer = 0;
        check(rover_model_param_info(i, &name, &unit, &lo, &hi, &integer), "cannot describe a parameter");
        table.row({name, model_param(model.get(), name), unit, strf("[%g, %g]%s", lo, hi, integer ? " integer" : "")});
    }
    out(table.text(" "));
    return kExitOk;
}

int run_params_validate(const ParamsValidateOptions &o) {
    Model model = load_model(o.file);
    outf("%s: valid parameter file (%zu parameters, fingerprint %s)\n", name(o.file).c_str(), rover_model_param_count(),
         model_fingerprint_hex(model.get()).c_str());
    return kExitOk;
}

}  // namespace

void register_policy(CLI::App &app, Action &action) {
    CLI::App *policy = app.add_subcommand("policy", "Inspect policy and learner files");
    policy->require_subcommand(1);
    auto o = std::make_shared<PolicyShowOptions>();
    CLI::App *show = policy->add_subcommand(
        "show", "Show a policy's actions per abstract state (time bin x importance) and its thresholds per time bin");
    show->add_option("FILE", o->file, "Policy or learner file")->required()->type_name("")->check(NonEmptyFile);
    add_params_option(show, o->params);
    add_format_option(show, o->format, {"table", "json"});
    add_allow_mismatch_flag(show, o->allow_mismatch);
    show->callback([o, &action] { action = [o] { return run_policy_show(*o); }; });
}

void register_params(CLI::App &app, Action &action) {
    CLI::App *params = app.add_subcommand("params", "Show or validate model parameter files");
    params->require_subcommand(1);
    auto so = std::make_shared<ParamsShowOptions>();
    CLI::App *show = params->add_subcommand("show", "Print the parameters (the built-in defaults, or FILE's) as JSON");
    show->add_option("FILE", so->file, "Parameter file; default: the built-in defaults")->type_name("")->check(NonEmptyFile);
    add_format_option(show, so->format, {"json", "table"});
    show->callback([so, &action] { action = [so] { return run_params_show(*so); }; });

    auto vo = std::make_shared<ParamsValidateOptions>();
    CLI::App *validate = params->add_subcommand("validate", "Check a parameter file; exit 0 if valid, 1 if not");
    validate->add_option("FILE", vo->file, "Parameter file")->required()->type_name("")->check(NonEmptyFile);
    validate->callback([vo, &action] { action = [vo] { return run_params_validate(*vo); }; });
}

}  // namespace rover_cli
