// The subcommands of the rover-mdp command. Each register_* function adds
// its subcommand to the application; when that subcommand is parsed, its
// callback stores in `action` the function that runs it.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common.hpp"
#include "options.hpp"
#include "output.hpp"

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

// Shared progress of one or several learners running at once (shown on a
// terminal only).
struct LearnProgress;

// A new learner with the settings applied (the abstraction of the settings,
// the algorithm, the action set, alpha, epsilon, initial Q and, for sarsa,
// lambda), before any episode.
Learner create_learner(const rover_model *model, const LearnSettings &s);

// Creates a learner with the abstraction of the settings (the paper's:
// time_bins x 10 importance, no other bins), applies them and runs it.
Learner learn(const rover_model *model, const LearnSettings &s, LearnProgress *progress, std::size_t index);

// Runs one learner per seed, up to `workers` at a time on their own threads
// (each learner is single-threaded and independent: results do not depend on
// the number of workers). Shows combined progress on a terminal.
std::vector<Learner> learn_seeds(const rover_model *model, const LearnSettings &base,
                                 const std::vector<std::uint64_t> &seeds, unsigned workers, const std::string &label);

unsigned worker_count(std::uint32_t threads);

}  // namespace rover_cli
