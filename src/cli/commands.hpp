// The subcommands of the rover-mdp command. Each register_* function adds
// its subcommand to the application; when that subcommand is parsed, its
// callback stores in `action` the function that runs it.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common.hpp"
#include "jobs.hpp"
#include "options.hpp"
#include "output.hpp"
#include "progress.hpp"

namespace rover_cli {

using Action = std::function<int()>;

void register_thresholds(CLI::App &app, Action &action);
void register_evaluate(CLI::App &app, Action &action);
void register_compare(CLI::App &app, Action &action);
void register_learn(CLI::App &app, Action &action);
void register_reproduce(CLI::App &app, Action &action);
void register_policy(CLI::App &app, Action &action);
void register_params(CLI::App &app, Action &action);
void register_simulate(CLI::App &app, Action &action);
void register_sweep(CLI::App &app, Action &action);
void register_solve(CLI::App &app, Action &action);
void register_benchmark(CLI::App &app, Action &action);
// The `experiment` group's subcommands: `learners` (cmd_experiment.cpp) and
// `variants` (cmd_experiment_variants.cpp).
void register_experiment_learners(CLI::App &experiment, Action &action);
void register_experiment_variants(CLI::App &experiment, Action &action);
#ifdef ROVER_CLI_HAVE_CALIBRATE
void register_calibrate(CLI::App &app, Action &action);
#endif

// --- learning, shared by learn and reproduce -------------------------------

// The learner's settings; alpha, epsilon and initial_q default to the
// library's (rover_learner_options_init(): the paper's), the episode count
// and the seed to the command's (the library has no episode count).
struct LearnSettings {
    std::uint64_t episodes = 1000000;
    double alpha = library_learner_defaults().alpha;
    double epsilon = library_learner_defaults().epsilon;
    double initial_q = library_learner_defaults().initial_q;
    std::uint32_t time_bins = 6;
    std::uint64_t seed = kDefaultSeed;
    // The other factors of the abstraction (rover_abstraction_create); 1: not binned.
    std::uint32_t battery_bins = 1, storage_bins = 1, difficulty_bins = 1;
    // The learner (rover-mdp/learners.h): a rover_learner_algorithm, a rover_action_set, SARSA's trace decay.
    int algorithm = 0, actions = 0;
    double lambda = 0.8;
};

// Progress of one or several learners running at once, on one meter whose
// total is the episodes of all of them.
class LearnProgress {
public:
    LearnProgress(const std::string &label, std::uint64_t total, std::size_t learners);
    // Learner `index` has reached `episodes`; mean_return is shown when it is the only one.
    void report(std::size_t index, std::uint64_t episodes, double mean_return);
    ProgressMeter meter;

private:
    std::mutex mutex_;
    std::vector<std::uint64_t> done_;
};

// While it lives, a learner reports its episodes to `progress` (when
// progress is shown) as learner `index`, on its way to `target`; with
// stop_on_signal, a SIGINT or SIGTERM caught by `learn` stops the learner at
// the next episode boundary (rover_learner_run then returns
// ROVER_E_CANCELLED). The one progress callback of the command's learners.
class LearnerReport {
public:
    LearnerReport(rover_learner *learner, LearnProgress *progress, std::size_t index, std::uint64_t target,
                  bool stop_on_signal);
    ~LearnerReport();
    LearnerReport(const LearnerReport &) = delete;
    LearnerReport &operator=(const LearnerReport &) = delete;
    int on_report(std::uint64_t episodes_done, std::uint64_t episodes_total, double mean_return);

private:
    rover_learner *learner_;
    LearnProgress *progress_;
    std::size_t index_;
    bool stop_on_signal_, attached_ = false;
    std::uint64_t print_every_ = 1, last_ = 0, since_ = 0;
    double sum_ = 0.0;
};

// A new learner with the settings applied (the abstraction of the settings,
// the algorithm, the action set, alpha, epsilon, initial Q and, for sarsa,
// lambda), before any episode.
Learner create_learner(const rover_model *model, const LearnSettings &s);

// Creates a learner with the abstraction of the settings (the paper's:
// time_bins x 10 importance, no other bins), applies them and runs it.
Learner learn(const rover_model *model, const LearnSettings &s, LearnProgress *progress, std::size_t index);

// Runs one learner per seed, up to `workers` at a time (run_jobs: each
// learner is single-threaded and independent, so results do not depend on
// the number of workers), with one progress meter for all.
std::vector<Learner> learn_seeds(const rover_model *model, const LearnSettings &base,
                                 const std::vector<std::uint64_t> &seeds, unsigned workers, const std::string &label);

unsigned worker_count(std::uint32_t threads);

}  // namespace rover_cli
