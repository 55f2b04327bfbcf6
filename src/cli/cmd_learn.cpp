// learn: the learners of docs/learners.md; also the learning, the progress
// report and the signal handling used by reproduce and the experiments.
#include <algorithm>
#include <cmath>
#include <csignal>
#include <memory>
#include <mutex>
#include <thread>

#include <signal.h>

#include "commands.hpp"
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/benchmark.h"
#include "rover-mdp/learners.h"
#include "solver_handle.hpp"

namespace rover_cli {

// --- checkpoints and signals (docs/cli.md, "learn") -------------------------

namespace {

// Set by the handler, read at each episode boundary by the progress
// callback: the handler does nothing else (async-signal-safe).
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) { g_stop_signal = sig; }

// The one progress callback of every learner the command runs. Called
// through the C API: no exception may leave it. A line that cannot be
// formatted (out of memory) is skipped, the learning goes on.
int on_progress(uint64_t episodes_done, uint64_t episodes_total, double mean_return, double, void *user_data) noexcept try {
    return static_cast<LearnerReport *>(user_data)->on_report(episodes_done, episodes_total, mean_return);
} catch (...) {
    return 0;
}

}  // namespace

LearnProgress::LearnProgress(const std::string &label, std::uint64_t total, std::size_t learners)
    : meter(label, static_cast<double>(total), "episodes"), done_(learners, 0) {}

void LearnProgress::report(std::size_t index, std::uint64_t episodes, double mean_return) {
    std::uint64_t sum = 0;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        done_[index] = episodes;
        for (std::uint64_t d : done_) sum += d;
    }
    meter.update(static_cast<double>(sum), done_.size() == 1 ? strf("recent mean return %.1f", mean_return) : "");
}

LearnerReport::LearnerReport(rover_learner *learner, LearnProgress *progress, std::size_t index, std::uint64_t target,
                             bool stop_on_signal)
    : learner_(learner), progress_(progress_enabled() ? progress : nullptr), index_(index),
      stop_on_signal_(stop_on_signal) {
    std::uint64_t done = 0;
    check(rover_learner_episodes(learner, &done), "cannot read the learner");
    last_ = done;
    print_every_ = std::max<std::uint64_t>((target - std::min(done, target)) / 100, 1000);
    if (!progress_ && !stop_on_signal_) return;
    // A stop is seen at the next episode boundary: a report every episode.
    const std::uint64_t every = stop_on_signal_ ? 1 : print_every_;
    check(rover_learner_set_progress(learner, on_progress, every, 0, this), "cannot set the progress report");
    attached_ = true;
}

LearnerReport::~LearnerReport() {
    // This object is the callback's user data: detach before it goes.
    if (attached_) rover_learner_set_progress(learner_, nullptr, 0, 0, nullptr);
}

int LearnerReport::on_report(std::uint64_t episodes_done, std::uint64_t episodes_total, double mean_return) {
    if (stop_on_signal_ && g_stop_signal != 0) return 1;
    sum_ += mean_return;
    ++since_;
    if (progress_ && (episodes_done >= last_ + print_every_ || episodes_done == episodes_total)) {
        progress_->report(index_, episodes_done, sum_ / static_cast<double>(since_));
        sum_ = 0.0;
        since_ = 0;
        last_ = episodes_done;
    }
    return 0;
}

unsigned worker_count(std::uint32_t threads) {
    if (threads != 0) return threads;
    unsigned hw = std::thread::hardware_concurrency();
    return hw == 0 ? 1u : hw;
}

Learner create_learner(const rover_model *model, const LearnSettings &s) {
    rover_abstraction *a = nullptr;
    check(rover_abstraction_create(&a, model, s.time_bins, s.battery_bins, s.storage_bins, s.difficulty_bins),
          "cannot create the abstraction");
    Abstraction abstraction(a);
    rover_learner *l = nullptr;
    if (s.algorithm == 0 && s.actions == 0) {
        check(rover_learner_create(&l, model, abstraction.get(), s.seed), "cannot create the learner");
    } else {
        rover_learner_options lo = ROVER_LEARNER_OPTIONS_INIT;
        lo.algorithm = s.algorithm;
        lo.actions = s.actions;
        lo.abstraction = abstraction.get();
        lo.seed = s.seed;
        check(rover_learner_create_ext(&l, model, &lo), "cannot create the learner");
    }
    Learner learner(l);
    if (s.algorithm == ROVER_LEARNER_SARSA) check(rover_learner_set(learner.get(), "lambda", s.lambda), "cannot set lambda");
    check(rover_learner_set(learner.get(), "alpha", s.alpha), "cannot set alpha");
    check(rover_learner_set(learner.get(), "epsilon", s.epsilon), "cannot set epsilon");
    check(rover_learner_set(learner.get(), "initial_q", s.initial_q), "cannot set initial_q");
    return learner;
}

Learner learn(const rover_model *model, const LearnSettings &s, LearnProgress *progress, std::size_t index) {
    Learner learner = create_learner(model, s);
    LearnerReport report(learner.get(), progress, index, s.episodes, false);
    check(rover_learner_run(learner.get(), s.episodes), "learning failed");
    return learner;
}

std::vector<Learner> learn_seeds(const rover_model *model, const LearnSettings &base,
                                 const std::vector<std::uint64_t> &seeds, unsigned workers, const std::string &label) {
    LearnProgress progress(label, base.episodes * seeds.size(), seeds.size());
    std::vector<Learner> result(seeds.size());
    run_jobs(seeds.size(), workers, [&](std::size_t i) {
        LearnSettings s = base;
        s.seed = seeds[i];
        result[i] = learn(model, s, &progress, i);
    });
    return result;
}

namespace {

struct LearnOptions {
    std::string params;
    std::string out;
    LearnSettings settings;  // the typed options bind to it
    bool time_bins_given = false;
    std::string abstraction;  // needs the model (storage capacity): parsed in run_learn
    bool abstraction_given = false;
    std::string format = "table";
    std::string algorithm = "mc";
    std::string actions = "macro";
    std::uint64_t checkpoint_every = 0;  // 0: no checkpoints, signals not caught
    std::string resume;                  // a learner file to continue
    std::string warm_start;              // a macro learner file to start a primitive learner from
    // Shaping (docs/learners.md, "Warm start from a policy" and "Shaping").
    std::string warm_start_policy;               // threshold:K or a policy file of any kind
    std::uint64_t warm_start_episodes = 100000;
    std::uint64_t warm_start_seed = 0;
    bool warm_start_seed_given = false;
    std::string potential;                       // a solver-policy file
    std::string shaping;                         // "solver": solve the model here
    double shaping_time_step = 0.03125, shaping_battery_step = 0.1;
};

// Sets the potential of --potential or --shaping solver, if any. A solve
// here uses the learner's action set (the solver's own default grid unless
// the steps are given).
void set_shaping(rover_learner *l, const rover_model *model, const LearnOptions &o, int actions) {
    if (!o.potential.empty()) {
        Policy p = load_policy_file(model, o.potential, false);
        check(rover_learner_set_potential(l, p.get()), "--potential " + quoted(o.potential));
    } else if (o.shaping == "solver") {
        rover_solver_options so = ROVER_SOLVER_OPTIONS_INIT;
        so.actions = actions == ROVER_ACTIONS_PRIMITIVE ? ROVER_SOLVER_PRIMITIVE : ROVER_SOLVER_MACRO;
        so.time_step = o.shaping_time_step;
        so.battery_step = o.shaping_battery_step;
        rover_solver *sv = nullptr;
        check(rover_solver_create(&sv, model, &so), "--shaping solver: cannot create the solver");
        Solver solver(sv);
        check(rover_solver_run(solver.get(), nullptr, nullptr), "--shaping solver: the solve failed");
        rover_policy *p = nullptr;
        check(rover_solver_policy(solver.get(), &p), "--shaping solver");
        Policy policy(p);
        check(rover_learner_set_potential(l, policy.get()), "--shaping solver");
    }
}

// --warm-start-policy: after the potential, so that the returns are shaped
// as the learning's will be.
void warm_start_from_policy(rover_learner *l, const rover_model *model, const LearnOptions &o,
                            std::uint64_t learning_seed) {
    if (o.warm_start_policy.empty()) return;
    Policy p = make_policy(model, parse_policy_spec("--warm-start-policy", o.warm_start_policy), false);
    const std::uint64_t seed = o.warm_start_seed_given ? o.warm_start_seed : learning_seed + 1;
    check(rover_learner_warm_start_policy(l, p.get(), o.warm_start_episodes, seed),
          "--warm-start-policy " + quoted(o.warm_start_policy));
}

// Catches SIGINT and SIGTERM while it lives. SA_RESETHAND: a second signal
// kills the command at once (the files are written atomically, so a
// checkpoint already written stays whole).
class StopSignals {
public:
    explicit StopSignals(bool active) : active_(active) {
        if (!active_) return;
        g_stop_signal = 0;
        struct sigaction sa {};
        sa.sa_handler = on_stop_signal;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESETHAND;
        sigaction(SIGINT, &sa, &old_int_);
        sigaction(SIGTERM, &sa, &old_term_);
    }
    ~StopSignals() {
        if (!active_) return;
        sigaction(SIGINT, &old_int_, nullptr);
        sigaction(SIGTERM, &old_term_, nullptr);
    }
    StopSignals(const StopSignals &) = delete;
    StopSignals &operator=(const StopSignals &) = delete;

private:
    bool active_;
    struct sigaction old_int_ {}, old_term_ {};
};

std::uint64_t episodes_of(const rover_learner *l) {
    std::uint64_t n = 0;
    check(rover_learner_episodes(l, &n), "cannot read the learner");
    return n;
}

void save(const rover_learner *l, const std::string &out) {
    check(rover_learner_save(l, out.c_str()), "cannot save the learner to " + quoted(out));
}

// Runs the learner on to `target` episodes, saving it to `out` whenever its
// episode count reaches a multiple of `every` (0: never) and at the end.
// With `every` > 0, SIGINT and SIGTERM stop the run at the next episode
// boundary (the learner is saved there); returns the signal, or 0 when the
// run reached its target.
int drive(rover_learner *l, std::uint64_t target, std::uint64_t every, const std::string &out) {
    const bool catching = every > 0;
    StopSignals signals(catching);
    std::uint64_t done = episodes_of(l);
    LearnProgress progress("learning", target, 1);
    progress.meter.start_from(static_cast<double>(std::min(done, target)));
    int rc = ROVER_OK;
    {
        LearnerReport report(l, &progress, 0, target, catching);
        while (done < target && g_stop_signal == 0) {
            std::uint64_t chunk = target - done;
            if (every) chunk = std::min(chunk, every - done % every);
            rc = rover_learner_run(l, chunk);
            done = episodes_of(l);
            if (rc == ROVER_E_CANCELLED && g_stop_signal != 0) {
                rc = ROVER_OK;
                break;
            }
            if (rc != ROVER_OK) break;
            if (every && done < target) save(l, out);
        }
    }
    progress.meter.finish();
    check(rc, "learning failed");
    save(l, out);
    // A signal that comes once every episode is done changes nothing.
    return done < target ? static_cast<int>(g_stop_signal) : 0;
}

void learner_settings(const rover_learner *l, LearnSettings &s, std::string &algorithm, std::string &actions) {
    rover_learner_options lo = ROVER_LEARNER_OPTIONS_INIT;
    check(rover_learner_options_get(l, &lo), "cannot read the learner");
    s.seed = lo.seed;
    s.algorithm = lo.algorithm;
    s.actions = lo.actions;
    s.alpha = lo.alpha;
    s.epsilon = lo.epsilon;
    s.initial_q = lo.initial_q;
    check(rover_learner_get(l, "lambda", &s.lambda), "cannot read the learner");
    const char *alg = nullptr;
    check(rover_learner_algorithm_name(lo.algorithm, &alg), "cannot read the learner");
    algorithm = alg;
    actions = lo.actions == ROVER_ACTIONS_PRIMITIVE ? "primitive" : "macro";
    rover_abstraction *a = nullptr;
    check(rover_learner_abstraction(l, &a), "cannot read the learner's abstraction");
    Abstraction abstraction(a);
    std::uint32_t bins[4] = {0, 0, 0, 0};
    check(rover_abstraction_bins(abstraction.get(), bins), "cannot read the learner's abstraction");
    s.time_bins = bins[0];
    s.battery_bins = bins[1];
    s.storage_bins = bins[2];
    s.difficulty_bins = bins[3];
}

// --abstraction time=T,battery=B,storage=S,difficulty=D: any subset, each
// key once, in any order; the keys not given keep their defaults (6 time
// bins or --time-bins, no other bins). Bounds that depend on the model
// (storage) are checked here too, so that every bad spec is a usage error.
void parse_abstraction(const std::string &text, bool time_bins_given, const rover_model *model, LearnSettings &s) {
    const std::string opt = "--abstraction";
    const std::string form = " (expected KEY=N[,KEY=N...] with KEY one of time, battery, storage, difficulty)";
    if (text.empty()) throw UsageError(opt + ": empty specification" + form);
    const int storage_capacity = static_cast<int>(model_param(model, "storage_capacity"));
    std::vector<std::string> seen;
    for (const std::string &item : split_list(text)) {
        const std::size_t eq = item.find('=');
        if (item.empty() || eq == std::string::npos || eq == 0) {
            throw UsageError(opt + ": '" + item + "' is not KEY=N" + form);
        }
        const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
        if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
            throw UsageError(opt + ": '" + key + "' is given twice");
        }
        seen.push_back(key);
        const std::string what = opt + " " + key;
        if (key == "time") {
            if (time_bins_given) throw UsageError(opt + ": time= and --time-bins both give the time bins; give one");
            s.time_bins = static_cast<std::uint32_t>(parse_uint(what, value, 1, ROVER_MAX_BINS));
        } else if (key == "battery") {
            s.battery_bins = static_cast<std::uint32_t>(parse_uint(what, value, 1, ROVER_MAX_BINS));
        } else if (key == "storage") {
            // Storage bins split the values 0..storage_capacity: at most one bin per value.
            s.storage_bins = static_cast<std::uint32_t>(
                parse_uint(what, value, 1, static_cast<std::uint64_t>(storage_capacity) + 1));
        } else if (key == "difficulty") {
            s.difficulty_bins = static_cast<std::uint32_t>(parse_uint(what, value, 1, 3));
            if (s.difficulty_bins == 2) throw UsageError(what + ": 2 bins are not allowed (1: not binned, 3: one per difficulty)");
        } else {
            throw UsageError(opt + ": unknown key '" + key + "'" + form);
        }
    }
}

// The benchmark's seeds are reserved for evaluation (docs/benchmark.md): a
// learner neither learns on them (seed) nor reports progress on them (seed + 1).
void refuse_benchmark_seed(const std::string &what, std::uint64_t seed) {
    int reserved = 0, next_reserved = 0;
    check(rover_benchmark_reserved(seed, &reserved), "cannot read the reserved seeds");
    check(rover_benchmark_reserved(seed + 1, &next_reserved), "cannot read the reserved seeds");
    if (reserved || next_reserved) {
        throw UsageError(what + " " + std::to_string(seed) + ": the seeds " + std::to_string(ROVER_BENCHMARK_SEED) +
                         " to " + std::to_string(ROVER_BENCHMARK_SEED + ROVER_BENCHMARK_STREAMS - 1) +
                         " are reserved for `rover-mdp benchmark` (docs/benchmark.md); choose another seed");
    }
}

// The learner to drive: the one of --resume (its settings read back into
// `s`), or a new one with the settings, its shaping and its warm start.
Learner start_learner(const rover_model *model, const LearnOptions &o, LearnSettings &s, std::string &algorithm,
                      std::string &actions, std::uint64_t &resumed_from) {
    Learner learner;
    if (!o.resume.empty()) {
        rover_learner *l = nullptr;
        check(rover_learner_load(&l, model, o.resume.c_str(), 0), "cannot resume " + quoted(o.resume));
        learner.reset(l);
        learner_settings(learner.get(), s, algorithm, actions);
        refuse_benchmark_seed("--resume: the file's seed", s.seed);
        resumed_from = episodes_of(learner.get());
        set_shaping(learner.get(), model, o, s.actions);
        if (resumed_from > s.episodes) {
            throw RuntimeError("--resume: " + quoted(o.resume) + " has already learned " + std::to_string(resumed_from) +
                               " episodes, more than --episodes " + std::to_string(s.episodes) +
                               " (the total to reach, not the episodes to add)");
        }
        return learner;
    }
    learner = create_learner(model, s);
    set_shaping(learner.get(), model, o, s.actions);
    warm_start_from_policy(learner.get(), model, o, s.seed);
    if (!o.warm_start.empty()) {
        rover_learner *from = nullptr;
        check(rover_learner_load(&from, model, o.warm_start.c_str(), 0), "--warm-start: cannot load " + quoted(o.warm_start));
        Learner source(from);
        check(rover_learner_warm_start(learner.get(), source.get()), "--warm-start " + quoted(o.warm_start));
    }
    return learner;
}

// The summary of a finished run, as a table or JSON.
void print_learned(const rover_model *model, const rover_learner *learner, const LearnOptions &o,
                   const LearnSettings &s, const std::string &algorithm, const std::string &actions,
                   std::uint64_t resumed_from) {
    const std::string &format = o.format;
    rover_policy *p = nullptr;
    check(rover_learner_policy(learner, &p), "cannot extract the learned policy");
    Policy policy(p);
    // A primitive-action policy has no investigate thresholds.
    std::vector<int> th;
    if (s.actions == ROVER_ACTIONS_MACRO) th = policy_thresholds(policy.get());
    std::size_t states = 0;
    check(rover_learner_state_count(learner, &states), "cannot read the learner");

    if (format == "json") {
        Record r;
        r.add("out", name(o.out))
            .add("episodes", s.episodes)
            .add("seed", s.seed)
            .add("alpha", s.alpha)
            .add("epsilon", s.epsilon)
            .add("initial_q", s.initial_q);
        if (s.algorithm != 0 || s.actions != 0) {
            r.add("algorithm", algorithm).add("actions", actions);
            if (s.algorithm == ROVER_LEARNER_SARSA) r.add("lambda", s.lambda);
        }
        r.add("time_bins", s.time_bins)
            .add("battery_bins", s.battery_bins)
            .add("storage_bins", s.storage_bins)
            .add("difficulty_bins", s.difficulty_bins)
            .add("states", states)
            .add("model_fingerprint", model_fingerprint_hex(model));
        if (!o.resume.empty()) r.add("resumed_from", resumed_from);
        if (o.checkpoint_every > 0) r.add("checkpoint_every", o.checkpoint_every);
        if (!o.warm_start.empty()) r.add("warm_start", name(o.warm_start));
        if (!o.warm_start_policy.empty()) {
            r.add("warm_start_policy", name(o.warm_start_policy)).add("warm_start_episodes", o.warm_start_episodes);
        }
        if (!o.potential.empty()) r.add("potential", name(o.potential));
        if (!o.shaping.empty()) {
            r.add("shaping", o.shaping).add("shaping_time_step", o.shaping_time_step)
                .add("shaping_battery_step", o.shaping_battery_step);
        }
        if (s.actions == ROVER_ACTIONS_MACRO) r.add_json("thresholds_per_time_bin", th);
        out_json(r.json());
    } else {
        outf("learned %llu episodes (seed %llu, alpha %g, epsilon %g, initial Q %g)\n",
             static_cast<unsigned long long>(s.episodes), static_cast<unsigned long long>(s.seed), s.alpha, s.epsilon,
             s.initial_q);
        if (s.battery_bins == 1 && s.storage_bins == 1 && s.difficulty_bins == 1) {
            outf("abstraction: %u time bins x %d importance values = %zu states\n", s.time_bins, ROVER_IMPORTANCE_LEVELS,
                 states);
        } else {
            outf("abstraction: %u time x %u battery x %u storage x %u difficulty bins x %d importance values = %zu "
                 "states\n",
                 s.time_bins, s.battery_bins, s.storage_bins, s.difficulty_bins, ROVER_IMPORTANCE_LEVELS, states);
        }
        if (s.algorithm != 0 || s.actions != 0) outf("algorithm %s over the %s actions\n", algorithm.c_str(), actions.c_str());
        if (s.actions == ROVER_ACTIONS_MACRO) outf("thresholds per time bin (bin 0 = start of the day): %s\n", join(th).c_str());
        if (!o.resume.empty()) {
            outf("resumed from %s at %llu episodes\n", name(o.resume).c_str(), static_cast<unsigned long long>(resumed_from));
        }
        if (!o.warm_start.empty()) outf("warm-started from %s\n", name(o.warm_start).c_str());
        if (!o.warm_start_policy.empty()) {
            outf("warm-started from the policy %s (%llu episodes)\n", name(o.warm_start_policy).c_str(),
                 static_cast<unsigned long long>(o.warm_start_episodes));
        }
        if (!o.potential.empty()) outf("shaped with the potential of %s\n", name(o.potential).c_str());
        if (!o.shaping.empty()) {
            outf("shaped with the solver's value (time step %g h x battery step %g Ah)\n", o.shaping_time_step,
                 o.shaping_battery_step);
        }
        outf("saved to %s\n", name(o.out).c_str());
    }
}

int run_learn(const LearnOptions &o) {
    LearnSettings s = o.settings;
    std::string algorithm = o.algorithm, actions = o.actions;
    // --algorithm is checked against the names when it is read (OneOf), so
    // the library's parser only maps it.
    check(rover_learner_algorithm_parse(o.algorithm.c_str(), &s.algorithm), "--algorithm");
    s.actions = o.actions == "primitive" ? ROVER_ACTIONS_PRIMITIVE : ROVER_ACTIONS_MACRO;
    if (o.out.empty()) throw UsageError("--out: expected a file name, got an empty string");
    if (!o.warm_start.empty() && s.actions != ROVER_ACTIONS_PRIMITIVE) {
        throw UsageError("--warm-start: starts a primitive-action learner from a macro one; give --actions primitive");
    }
    Model model = load_model(o.params);
    if (!o.abstraction.empty() || o.abstraction_given) parse_abstraction(o.abstraction, o.time_bins_given, model.get(), s);
    check_writable("--out", o.out);
    if (o.resume.empty()) refuse_benchmark_seed("--seed", s.seed);
    if (o.warm_start_seed_given) refuse_benchmark_seed("--warm-start-seed", o.warm_start_seed);

    std::uint64_t resumed_from = 0;
    Learner learner = start_learner(model.get(), o, s, algorithm, actions, resumed_from);
    const int stopped_by = drive(learner.get(), s.episodes, o.checkpoint_every, o.out);
    if (stopped_by != 0) {
        const std::uint64_t done = episodes_of(learner.get());
        const std::string every =
            o.checkpoint_every > 0 ? " --checkpoint-every " + std::to_string(o.checkpoint_every) : std::string();
        print_error(std::string("learn: stopped by ") + (stopped_by == SIGINT ? "SIGINT" : "SIGTERM") + " after " +
                    std::to_string(done) + " of " + std::to_string(s.episodes) + " episodes; the learner is saved in " +
                    quoted(o.out) + "; continue with: rover-mdp learn --resume " + quoted(o.out) + " --episodes " +
                    std::to_string(s.episodes) + every + " --out FILE");
        return 128 + stopped_by;
    }
    print_learned(model.get(), learner.get(), o, s, algorithm, actions, resumed_from);
    return kExitOk;
}

}  // namespace

void register_learn(CLI::App &app, Action &action) {
    auto o = std::make_shared<LearnOptions>();
    CLI::App *sub = app.add_subcommand("learn", "Learn a policy by tabular control (mc, mc-every, q, sarsa, hierarchical) and save the learner");
    sub->add_option("--out", o->out, "Where to write the learner file (JSON, or binary over 65536 abstract states; also loadable as a policy)")
        ->type_name("FILE")
        ->required()
        ->check(NonEmptyFile);
    add_params_option(sub, o->params);
    LearnSettings &ls = o->settings;
    add_episodes_option(sub, ls.episodes, "Learning episodes, 1 to " + std::to_string(ROVER_MAX_EPISODES));
    sub->add_option("--alpha", ls.alpha, "Learning rate, in (0, 1] (default: " + shown(ls.alpha) + ")")
        ->type_name("X")
        ->transform(RealNumber(0.0, 1.0, true, false));
    sub->add_option("--epsilon", ls.epsilon, "Exploration probability, in [0, 1] (default: " + shown(ls.epsilon) + ")")
        ->type_name("X")
        ->transform(RealNumber(0.0, 1.0));
    const std::string time_bins_default = std::to_string(ls.time_bins);
    CLI::Option *time_bins = sub->add_option("--time-bins", ls.time_bins,
                                             "Time bins of the abstraction, 1 to " + std::to_string(ROVER_MAX_BINS) +
                                                 " (default: " + time_bins_default + "; x 10 importance values)")
                                 ->type_name("N")
                                 ->transform(WholeNumber(1, ROVER_MAX_BINS));
    CLI::Option *abstraction =
        sub->add_option("--abstraction", o->abstraction,
                        "Abstraction bins, any subset of time=T,battery=B,storage=S,difficulty=D (default: time=" +
                            time_bins_default + " or --time-bins, the others 1: not binned; difficulty 1 or 3)")
            ->type_name("SPEC");
    sub->add_option("--initial-q", ls.initial_q, "Initial value of every Q entry, finite (default: " + shown(ls.initial_q) + ")")
        ->type_name("X")
        ->transform(RealNumber(-HUGE_VAL, HUGE_VAL));
    add_seed_option(sub, ls.seed, "; learning episode k uses the stream (seed, k)");
    add_format_option(sub, o->format, {"table", "json"});
    const std::vector<std::string> algorithms = learner_algorithm_names();
    std::string others;
    for (std::size_t i = 1; i < algorithms.size(); ++i) others += ", " + algorithms[i];
    sub->add_option("--algorithm", o->algorithm,
                    "Learning algorithm: " + algorithms.front() + " (the paper's first-visit Monte Carlo)" + others +
                        " (default: " + o->algorithm + "; docs/learners.md)")
        ->type_name("NAME")
        ->check(OneOf(algorithms));
    sub->add_option("--actions", o->actions, "Action set: macro (leave/investigate on arrival) or primitive (the four actions at every step; default: macro)")
        ->type_name("SET")
        ->check(OneOf({"macro", "primitive"}));
    CLI::Option *lambda = sub->add_option("--lambda", ls.lambda, "Trace decay of sarsa, in [0, 1] (default: " + shown(ls.lambda) + ")")
        ->type_name("X")
        ->transform(RealNumber(0.0, 1.0));
    sub->add_option("--checkpoint-every", o->checkpoint_every,
                    "Save the learner to --out (atomically) whenever its episode count reaches a multiple of N, and "
                    "at the end; SIGINT/SIGTERM then stop at the next episode boundary, save, and exit 130/143")
        ->type_name("N")
        ->transform(WholeNumber(1, ROVER_MAX_EPISODES));
    CLI::Option *resume =
        sub->add_option("--resume", o->resume,
                        "Continue the learner of FILE (its algorithm, settings, abstraction, seed and episode count) "
                        "up to --episodes in all; bit-identical to an uninterrupted run")
            ->type_name("FILE")
            ->check(NonEmptyFile);
    CLI::Option *warm = sub->add_option("--warm-start", o->warm_start,
                                        "Initialise the primitive learner's Q from the macro learner of FILE (same "
                                        "model and abstraction; docs/learners.md); needs --actions primitive")
                            ->type_name("FILE")
                            ->check(NonEmptyFile);
    CLI::Option *warm_policy =
        sub->add_option("--warm-start-policy", o->warm_start_policy,
                        "Initialise Q by a first-visit Monte Carlo evaluation of a policy: threshold:K or a policy, "
                        "learner or solver-policy file (docs/learners.md)")
            ->type_name("POLICY")
            ->check(NonEmptyFile);
    CLI::Option *warm_episodes =
        sub->add_option("--warm-start-episodes", o->warm_start_episodes,
                        "Episodes of that evaluation, 1 to " + std::to_string(ROVER_MAX_EPISODES) +
                            " (default: " + std::to_string(o->warm_start_episodes) + ")")
            ->type_name("N")
            ->transform(WholeNumber(1, ROVER_MAX_EPISODES));
    CLI::Option *warm_seed = sub->add_option("--warm-start-seed", o->warm_start_seed,
                                             "Seed of that evaluation's episodes (default: --seed + 1)")
                                 ->type_name("S")
                                 ->transform(WholeNumber(0, UINT64_MAX));
    CLI::Option *potential =
        sub->add_option("--potential", o->potential,
                        "Potential-based shaping with the values of a solver-policy file (rover-mdp solve --out); "
                        "give it again on --resume")
            ->type_name("FILE")
            ->check(NonEmptyFile);
    CLI::Option *shaping = sub->add_option("--shaping", o->shaping,
                                           "Potential-based shaping: 'solver' solves the model here (the learner's "
                                           "action set) and shapes with its value; give it again on --resume")
                               ->type_name("solver")
                               ->check(OneOf({"solver"}));
    CLI::Option *shaping_time = sub->add_option("--shaping-time-step", o->shaping_time_step,
                                                "Time cell width of that solve, hours (default: " +
                                                    shown(o->shaping_time_step) + ")")
                                    ->type_name("H")
                                    ->transform(RealNumber(0.0, HUGE_VAL, true, false));
    CLI::Option *shaping_battery = sub->add_option("--shaping-battery-step", o->shaping_battery_step,
                                                   "Battery cell width of that solve, Ah (default: " +
                                                       shown(o->shaping_battery_step) + ")")
                                       ->type_name("A")
                                       ->transform(RealNumber(0.0, HUGE_VAL, true, false));
    warm_episodes->needs(warm_policy);
    warm_seed->needs(warm_policy);
    warm_policy->excludes(warm);
    potential->excludes(shaping);
    shaping_time->needs(shaping);
    shaping_battery->needs(shaping);
    resume->excludes(warm_policy);
    // A resumed learner carries its settings: none may be given again.
    for (const char *name : {"--alpha", "--epsilon", "--time-bins", "--abstraction", "--initial-q", "--seed",
                             "--algorithm", "--actions"}) {
        resume->excludes(sub->get_option(name));
    }
    resume->excludes(lambda);
    resume->excludes(warm);
    sub->callback([o, time_bins, abstraction, warm_seed, &action] {
        o->time_bins_given = time_bins->count() > 0;
        o->warm_start_seed_given = warm_seed->count() > 0;
        o->abstraction_given = abstraction->count() > 0;
        action = [o] { return run_learn(*o); };
    });
}

}  // namespace rover_cli
