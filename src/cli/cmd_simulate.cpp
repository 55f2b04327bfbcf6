// simulate: one episode as a readable trace.
//
// The default trace has one line per decision (rover_sim_decide). With
// --primitive every primitive step is taken with rover_sim_step on one
// simulator, while a second simulator on the same episode runs the library's
// own macro-actions (rover_sim_investigate, then rover_sim_decide(LEAVE)) as
// the reference: the investigate macro's steps are replayed as the macro
// defines them (a picture while fewer than two were taken and storage is
// free, otherwise a spectrometer run), the leave as LEAVE steps until the
// step counts agree (a LEAVE the battery cannot pay for is carried out as a
// wait), and both simulators are checked to agree after every decision.
//
// A primitive-action solver policy (rover-mdp solve --actions primitive)
// has no decisions: it is traced one primitive step per line, each chosen
// by rover_policy_act.
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/experimental.h"

#include <memory>

#include <optional>

#include "commands.hpp"

namespace rover_cli {

namespace {

struct SimulateOptions {
    std::string params;
    std::string policy;
    int threshold = -1;  // -1: not given
    std::uint64_t seed = kDefaultSeed;
    std::uint64_t episode = 0;
    std::string format = "table";
    bool primitive = false;
    bool allow_mismatch = false;
};

struct Obs {
    double v[ROVER_OBS_SIZE];
    double time() const { return v[ROVER_OBS_TIME]; }
    double battery() const { return v[ROVER_OBS_BATTERY]; }
    int storage() const { return static_cast<int>(v[ROVER_OBS_STORAGE]); }
    int difficulty() const { return static_cast<int>(v[ROVER_OBS_DIFFICULTY]); }
    int importance() const { return static_cast<int>(v[ROVER_OBS_IMPORTANCE]); }
    int pictures() const { return static_cast<int>(v[ROVER_OBS_PICTURES]); }
    int spectrometer() const { return static_cast<int>(v[ROVER_OBS_SPECTROMETER]); }
    bool operator==(const Obs &o) const {
        for (int i = 0; i < ROVER_OBS_SIZE; ++i) {
            if (v[i] != o.v[i]) return false;
        }
        return true;
    }
};

Obs observe(const rover_sim *sim) {
    Obs o{};
    check(rover_sim_observe(sim, o.v, ROVER_OBS_SIZE), "cannot observe the simulator");
    return o;
}

bool is_done(const rover_sim *sim) {
    int d = 0;
    check(rover_sim_is_done(sim, &d), "cannot read the simulator");
    return d != 0;
}

std::uint64_t step_count(const rover_sim *sim) {
    std::uint64_t n = 0;
    check(rover_sim_step_count(sim, &n), "cannot read the simulator");
    return n;
}

double total_reward(const rover_sim *sim) {
    double r = 0;
    check(rover_sim_total_reward(sim, &r), "cannot read the simulator");
    return r;
}

const char *difficulty_name(int d) {
    switch (d) {
        case ROVER_DIFFICULTY_EASY: return "easy";
        case ROVER_DIFFICULTY_MEDIUM: return "medium";
        case ROVER_DIFFICULTY_HARD: return "hard";
        default: return "?";
    }
}

const char *action_name(int a) {
    switch (a) {
        case ROVER_ACTION_LEAVE: return "leave";
        case ROVER_ACTION_PICTURE: return "picture";
        case ROVER_ACTION_SPECTROMETER: return "spectrometer";
        case ROVER_ACTION_WAIT: return "wait";
        default: return "?";
    }
}

ojson obs_json(const Obs &o) {
    return ojson{{"time", o.time()},          {"battery", o.battery()},   {"storage", o.storage()},
                 {"importance", o.importance()}, {"difficulty", difficulty_name(o.difficulty())},
                 {"pictures", o.pictures()},  {"spectrometer", o.spectrometer()}};
}

[[noreturn]] void disagree(const std::string &where) {
    throw RuntimeError("the primitive trace disagrees with the library's macro-actions " + where +
                       " (a library bug: please report it)");
}

// The JSON output is written as the episode runs, never held whole: a legal
// parameter set (day_length 1000 h, every duration 0.001 h) makes an
// episode of about 10^6 primitive steps, whose tree would take gigabytes.
// The text is what ordered_json::dump(2) prints for the whole document.
std::string reindent(const std::string &text, std::size_t spaces) {
    std::string pad(spaces, ' '), r = pad;
    for (char c : text) {
        r += c;
        if (c == '\n') r += pad;
    }
    return r;
}

// Writes the elements of one JSON array: "[", then each element on its own
// line, then "]" ("[]" when empty), at the given indentation.
class ArrayStream {
public:
    explicit ArrayStream(std::size_t indent) : indent_(indent) { out("["); }
    void add(const ojson &element) {
        out(std::string(first_ ? "\n" : ",\n") + reindent(element.dump(2), indent_ + 2));
        first_ = false;
    }
    void add_raw_start() {
        out(std::string(first_ ? "\n" : ",\n") + std::string(indent_ + 2, ' '));
        first_ = false;
    }
    void close() { out(first_ ? "]" : "\n" + std::string(indent_, ' ') + "]"); }

private:
    std::size_t indent_;
    bool first_ = true;
};

std::string json_field(std::size_t indent, const char *key, const ojson &v) {
    return std::string(indent, ' ') + ojson(key).dump() + ": " + reindent(v.dump(2), indent).substr(indent);
}

int run_simulate(const SimulateOptions &o) {
    const std::uint64_t seed = o.seed, episode = o.episode;
    const std::string &format = o.format;
    if (o.policy.empty() == (o.threshold < 0)) throw UsageError("give exactly one of --policy FILE and --threshold K");
    PolicySpec spec;
    if (o.threshold >= 0) {
        spec.is_threshold = true;
        spec.threshold = o.threshold;
        spec.text = "threshold:" + std::to_string(spec.threshold);
    } else if (o.policy.rfind("lookahead:", 0) == 0) {
        spec = parse_policy_spec("--policy", o.policy);
    } else {
        refuse_policy_spec_as_file("--policy", o.policy, "--threshold");
        spec.path = o.policy;
        spec.text = name(o.policy);
    }
    Model model = load_model(o.params);
    Policy policy = make_policy(model.get(), spec, o.allow_mismatch);

    rover_sim *raw = nullptr;
    check(rover_sim_create(&raw, model.get(), seed), "cannot create the simulator");
    Sim sim(raw);
    check(rover_sim_reset(sim.get(), seed, episode), "cannot reset the simulator");
    Sim ref;  // the reference of --primitive
    if (o.primitive) {
        check(rover_sim_create(&raw, model.get(), seed), "cannot create the simulator");
        ref.reset(raw);
        check(rover_sim_reset(ref.get(), seed, episode), "cannot reset the simulator");
    }

    const bool table = format == "table";
    int action_set = ROVER_SOLVER_MACRO;
    check(rover_policy_action_set(policy.get(), &action_set), "cannot read the policy");
    const auto ull = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
    if (table) {
        outf("episode %llu of seed %llu, policy %s, %s (fingerprint %s)\n", ull(episode), ull(seed), spec.text.c_str(),
             o.params.empty() ? "built-in defaults" : quoted(o.params).c_str(),
             model_fingerprint_hex(model.get()).c_str());
        outf("time = hours left in the day, battery in Ah, storage in free units of 1 M\n\n");
        if (!o.primitive && action_set != ROVER_SOLVER_PRIMITIVE) {
            outf("%4s  %9s  %7s  %7s  %10s  %-6s  %-11s  %8s  %8s\n", "#", "time left", "battery", "storage", "importance",
                 "diff.", "choice", "reward", "total");
        }
    }
    if (action_set == ROVER_SOLVER_PRIMITIVE) {
        if (table) {
            outf("primitive-action policy: one line per step\n");
            outf("%5s  %-12s  %9s  %7s  %7s  %10s  %-6s  %4s  %4s  %8s  %8s\n", "step", "action", "time left", "battery",
                 "storage", "importance", "diff.", "pics", "spec", "reward", "total");
        }
        // Streamed as the episode runs, like the decisions below: a trace's
        // memory does not grow with the episode.
        std::optional<ArrayStream> trace;
        if (!table) {
            out("{\n" + json_field(2, "seed", seed) + ",\n" + json_field(2, "episode", episode) + ",\n" +
                json_field(2, "policy", spec.text) + ",\n" + json_field(2, "primitive", true) + ",\n" +
                json_field(2, "action_set", "primitive") + ",\n" + "  \"steps_trace\": ");
            trace.emplace(2);
        }
        while (!is_done(sim.get())) {
            const Obs before = observe(sim.get());
            int action = 0;
            check(rover_policy_act(policy.get(), sim.get(), &action), "the policy failed");
            double r = 0;
            int done = 0;
            check(rover_sim_step(sim.get(), action, &r, &done), "the simulator failed");
            const std::uint64_t k = step_count(sim.get());
            const double total = total_reward(sim.get());
            if (table) {
                outf("%5llu  %-12s  %9.3f  %7.3f  %7d  %10d  %-6s  %4d  %4d  %8.3f  %8.3f\n", ull(k), action_name(action),
                     before.time(), before.battery(), before.storage(), before.importance(),
                     difficulty_name(before.difficulty()), before.pictures(), before.spectrometer(), r, total);
            } else {
                trace->add({{"step", k}, {"state", obs_json(before)}, {"action", action_name(action)}, {"reward", r},
                            {"total", total}});
            }
        }
        const double total = total_reward(sim.get());
        if (table) {
            outf("\nday over after %llu primitive steps: total reward %.3f\n", ull(step_count(sim.get())), total);
        } else {
            trace->close();
            out(",\n" + json_field(2, "steps", step_count(sim.get())) + ",\n" + json_field(2, "total_reward", total) +
                "\n}\n");
        }
        return kExitOk;
    }
    // The affordability rule of a drive (docs/model.md), with the library's
    // own double operations so that the result is the library's.
    const double day = model_param(model.get(), "day_length");
    const double window_low = day / 3.0, window_high = 2.0 * day / 3.0;
    const double drive_energy =
        model_param(model.get(), "traverse_energy_rate") * model_param(model.get(), "traverse_time_max");
    auto can_drive = [&](const Obs &s) {
        return (s.time() <= window_high && s.time() >= window_low) || s.battery() >= drive_energy;
    };
    std::optional<ArrayStream> decisions;
    if (!table) {
        out("{\n" + json_field(2, "seed", seed) + ",\n" + json_field(2, "episode", episode) + ",\n" +
            json_field(2, "policy", spec.text) + ",\n" + json_field(2, "primitive", o.primitive) + ",\n" +
            "  \"decisions\": ");
        decisions.emplace(2);
    }
    std::uint64_t n = 0;
    auto step_header = [&] {
        outf("    %5s  %-38s  %9s  %7s  %7s  %4s  %4s  %8s\n", "step", "action", "time left", "battery", "storage", "pics",
             "spec", "reward");
    };
    auto step_line = [&](std::uint64_t k, const std::string &label, const Obs &after, double r) {
        outf("    %5llu  %-38s  %9.3f  %7.3f  %7d  %4d  %4d  %8.3f\n", ull(k), label.c_str(), after.time(), after.battery(),
             after.storage(), after.pictures(), after.spectrometer(), r);
    };

    while (!is_done(sim.get())) {
        ++n;
        const Obs before = observe(sim.get());
        int choice = 0;
        check(rover_policy_choose(policy.get(), sim.get(), &choice), "the policy failed");
        const char *choice_name = choice == ROVER_CHOICE_INVESTIGATE ? "investigate" : "leave";
        ojson d{{"decision", n}, {"state", obs_json(before)}, {"choice", choice_name}};

        if (!o.primitive) {
            double r = 0;
            int done = 0;
            check(rover_sim_decide(sim.get(), choice, &r, &done), "the simulator failed");
            const double total = total_reward(sim.get());
            d["reward"] = r;
            d["total"] = total;
            if (table) {
                outf("%4llu  %9.3f  %7.3f  %7d  %10d  %-6s  %-11s  %8.3f  %8.3f\n", ull(n), before.time(), before.battery(),
                     before.storage(), before.importance(), difficulty_name(before.difficulty()), choice_name, r, total);
            } else {
                decisions->add(d);
            }
            continue;
        }

        // --- primitive trace, checked against the reference simulator ---
        if (table) {
            outf("decision %llu: site importance %d, %s; time left %.3f h, battery %.3f Ah, storage %d: %s\n", ull(n),
                 before.importance(), difficulty_name(before.difficulty()), before.time(), before.battery(),
                 before.storage(), choice_name);
            step_header();
        }
        // In JSON the decision's steps come before its reward and total,
        // which are known only after them.
        std::optional<ArrayStream> steps;
        if (!table) {
            decisions->add_raw_start();
            out("{\n" + json_field(6, "decision", n) + ",\n" + json_field(6, "state", obs_json(before)) + ",\n" +
                json_field(6, "choice", choice_name) + ",\n      \"steps\": ");
            steps.emplace(6);
        }
        double decision_reward = 0.0;
        auto do_step = [&](int action, const std::string &label) {
            double r = 0;
            int done = 0;
            check(rover_sim_step(sim.get(), action, &r, &done), "the simulator failed");
            decision_reward += r;
            const Obs after = observe(sim.get());
            const std::uint64_t k = step_count(sim.get());
            if (table) {
                step_line(k, label, after, r);
            } else {
                steps->add({{"step", k}, {"action", action_name(action)}, {"label", label}, {"reward", r},
                            {"state", obs_json(after)}});
            }
            return after;
        };

        if (choice == ROVER_CHOICE_INVESTIGATE) {
            double mr = 0;
            int mdone = 0;
            uint32_t macro_steps = 0;
            check(rover_sim_investigate(ref.get(), &mr, &mdone, &macro_steps), "the simulator failed");
            int picture = 0, run = 0;
            for (uint32_t i = 0; i < macro_steps; ++i) {
                if (is_done(sim.get())) disagree(strf("(decision %llu: the day ended before the macro's last step)", ull(n)));
                const Obs cur = observe(sim.get());
                if (cur.pictures() < 2 && cur.storage() > 0) {
                    ++picture;
                    Obs after = do_step(ROVER_ACTION_PICTURE, strf("investigate: picture (attempt %d)", picture));
                    (void)after;
                } else {
                    ++run;
                    Obs after = do_step(ROVER_ACTION_SPECTROMETER, strf("investigate: spectrometer (try %d)", run));
                    (void)after;
                }
            }
            if (!(observe(sim.get()) == observe(ref.get())) || is_done(sim.get()) != is_done(ref.get())) {
                disagree(strf("after the investigate macro of decision %llu", ull(n)));
            }
            if (table) {
                outf("    investigate macro: %u primitive steps (rover_sim_investigate reaches the same state)\n",
                     macro_steps);
            }
            d["macro_steps"] = macro_steps;
        }
        if (!is_done(ref.get())) {
            double lr = 0;
            int ldone = 0;
            check(rover_sim_decide(ref.get(), ROVER_CHOICE_LEAVE, &lr, &ldone), "the simulator failed");
        }
        const std::uint64_t target = step_count(ref.get());
        while (step_count(sim.get()) < target) {
            if (is_done(sim.get())) disagree(strf("(decision %llu: the day ended before the leave's last step)", ull(n)));
            const bool last = step_count(sim.get()) + 1 == target;
            // Every step but the last is a wait; the last one drives, unless
            // the day ends during a wait first. Which one it is follows from
            // the affordability rule, checked against the step counts.
            const bool drives = can_drive(observe(sim.get()));
            if (drives != last && !(last && is_done(ref.get()))) {
                disagree(strf("(decision %llu: the affordability of the drive)", ull(n)));
            }
            do_step(ROVER_ACTION_LEAVE, drives ? "leave: drive to the next site"
                                               : "leave: battery too low to drive, waits");
        }
        if (!(observe(sim.get()) == observe(ref.get())) || is_done(sim.get()) != is_done(ref.get()) ||
            total_reward(sim.get()) != total_reward(ref.get())) {
            disagree(strf("after decision %llu", ull(n)));
        }
        const double total = total_reward(sim.get());
        if (table) {
            outf("    reward of the decision %.3f, total %.3f%s\n\n", decision_reward, total,
                 is_done(sim.get()) ? " (the day is over)" : "");
        } else {
            steps->close();
            if (d.contains("macro_steps")) out(",\n" + json_field(6, "macro_steps", d["macro_steps"]));
            out(",\n" + json_field(6, "reward", decision_reward) + ",\n" + json_field(6, "total", total) + "\n    }");
        }
    }

    const double total = total_reward(sim.get());
    const std::uint64_t steps = step_count(sim.get());
    if (table) {
        outf("%sday over after %llu decisions and %llu primitive steps: total reward %.3f\n", o.primitive ? "" : "\n",
             ull(n), ull(steps), total);
    } else {
        decisions->close();
        out(",\n" + json_field(2, "decision_count", n) + ",\n" + json_field(2, "steps", steps) + ",\n" +
            json_field(2, "total_reward", total) + "\n}\n");
    }
    return kExitOk;
}

}  // namespace

void register_simulate(CLI::App &app, Action &action) {
    auto o = std::make_shared<SimulateOptions>();
    CLI::App *sub = app.add_subcommand("simulate", "Trace one episode: states, decisions and rewards");
    sub->add_option("--threshold", o->threshold, "Follow the threshold policy K (0..10)")
        ->type_name("K")
        ->transform(WholeNumber(0, 10));
    sub->add_option("--policy", o->policy, "Follow the policy of a policy or learner file, or lookahead:macro|primitive (the solver's lookahead policy)")
        ->type_name("FILE")
        ->check(NonEmptyFile);
    add_params_option(sub, o->params);
    add_seed_option(sub, o->seed);
    sub->add_option("--episode", o->episode,
                    "Episode index within the seed, 0 to 2^64-1 (default: " + shown(o->episode) + ")")
        ->type_name("N")
        ->transform(WholeNumber(0, UINT64_MAX));
    sub->add_flag("--primitive", o->primitive,
                  "Trace every primitive step (rover_sim_step), with the investigate and leave macro logic visible");
    add_format_option(sub, o->format, {"table", "json"});
    add_allow_mismatch_flag(sub, o->allow_mismatch);
    sub->callback([o, &action] { action = [o] { return run_simulate(*o); }; });
}

}  // namespace rover_cli
