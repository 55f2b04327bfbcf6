// Typed options of the subcommands. Every option is bound to a variable of
// its type; the validators below check the text strictly ("1e6" is a whole
// number, "010" is ten, "0x10" and "1.5" are not) and hand CLI11 a
// canonical text that it converts exactly.
// CLI11 prefixes a validator's message with the option's name, so every
// usage error names its option. Defaults shown by --help come from the
// library's options structs where the library has one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "rover-mdp/rover.h"

namespace rover_cli {

// Transforms: a whole number in [lo, hi] (rewritten in plain decimal), a
// signed one, a finite real in the interval (rewritten as a hexadecimal
// float, which CLI11's strtold reads back to the same double), one of the
// names (--format, --actions).
CLI::Validator WholeNumber(std::uint64_t lo, std::uint64_t hi);
CLI::Validator SignedWholeNumber(std::int64_t lo, std::int64_t hi);
CLI::Validator RealNumber(double lo, double hi, bool lo_open = false, bool hi_open = false);
CLI::Validator OneOf(const std::vector<std::string> &names);

// Refuses an empty file name.
extern const CLI::Validator NonEmptyFile;
// Refuses an empty directory name.
extern const CLI::Validator NonEmptyDir;

// The command's own conventions, for which the library has no default (its
// seeds default to 0 and it has no episode count).
constexpr std::uint64_t kDefaultSeed = 1;
constexpr std::uint64_t kDefaultEpisodes = 100000;
// The seed of the solver's lower bounds (solve, reproduce, the experiments): no other
// figure of the docs uses it, so a lower bound is never read off episodes
// another table was chosen on (docs/solver.md, "The lower bound").
constexpr std::uint64_t kLowerBoundSeed = 2501;

// The library's defaults (rover_*_options_init()).
rover_evaluate_options library_evaluate_defaults();
rover_compare_options library_compare_defaults();
rover_learner_options library_learner_defaults();

// The learner algorithms' names in the order of their values (the
// library's one table, rover_learner_algorithm_name()).
std::vector<std::string> learner_algorithm_names();

// A number as --help shows it: the shortest text that reads back exactly.
std::string shown(double v);
std::string shown(std::uint64_t v);

// --- options shared by several subcommands ---------------------------------

CLI::Option *add_params_option(CLI::App *sub, std::string &target);
// --seed N, 0 to 2^64-1; the description ends with the target's default.
CLI::Option *add_seed_option(CLI::App *sub, std::uint64_t &target, const std::string &extra = "");
// --episodes N, min to ROVER_MAX_EPISODES.
CLI::Option *add_episodes_option(CLI::App *sub, std::uint64_t &target, const std::string &what,
                                 std::uint64_t min = 1);
// --threads N, 0 to ROVER_MAX_THREADS (default: the library's).
CLI::Option *add_threads_option(CLI::App *sub, std::uint32_t &target);
CLI::Option *add_format_option(CLI::App *sub, std::string &target, const std::vector<std::string> &allowed);
CLI::Option *add_allow_mismatch_flag(CLI::App *sub, bool &target);

}  // namespace rover_cli
