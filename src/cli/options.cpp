#include "options.hpp"

#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/learners.h"

#include <cstdio>
#include <cstdlib>

#include "common.hpp"
#include "suggest.hpp"

namespace rover_cli {

CLI::Validator WholeNumber(std::uint64_t lo, std::uint64_t hi) {
    return CLI::Validator(
        [lo, hi](std::string &s) {
            std::uint64_t v = 0;
            std::string problem = uint_problem(s, lo, hi, v);
            if (problem.empty()) s = std::to_string(v);  // CLI11 would read "010" as octal
            return problem;
        },
        "", "whole number");
}

CLI::Validator SignedWholeNumber(std::int64_t lo, std::int64_t hi) {
    return CLI::Validator(
        [lo, hi](std::string &s) {
            std::int64_t v = 0;
            std::string problem = int_problem(s, lo, hi, v);
            if (problem.empty()) s = std::to_string(v);
            return problem;
        },
        "", "signed whole number");
}

CLI::Validator RealNumber(double lo, double hi, bool lo_open, bool hi_open) {
    return CLI::Validator(
        [=](std::string &s) {
            double v = 0.0;
            std::string problem = real_problem(s, lo, hi, lo_open, hi_open, v);
            if (problem.empty()) s = strf("%a", v);  // exact through strtold
            return problem;
        },
        "", "real number");
}

CLI::Validator OneOf(const std::vector<std::string> &names) {
    std::string list;
    for (const auto &a : names) list += (list.empty() ? "" : ", ") + a;
    return CLI::Validator(
        [names, list](std::string &s) {
            for (const auto &a : names) {
                if (a == s) return std::string();
            }
            return rover_cli::quoted(s) + " is not one of " + list + did_you_mean(s, names);
        },
        "", "one of");
}

const CLI::Validator NonEmptyFile(
    [](std::string &s) { return s.empty() ? std::string("expected a file name, got an empty string") : std::string(); },
    "", "non-empty file name");

const CLI::Validator NonEmptyDir(
    [](std::string &s) { return s.empty() ? std::string("expected a directory name, got an empty string") : std::string(); },
    "", "non-empty directory name");

rover_evaluate_options library_evaluate_defaults() {
    rover_evaluate_options o;
    check(rover_evaluate_options_init(&o, ROVER_EVALUATE_OPTIONS_VERSION), "cannot read the evaluation defaults");
    return o;
}

rover_compare_options library_compare_defaults() {
    rover_compare_options o;
    check(rover_compare_options_init(&o, ROVER_COMPARE_OPTIONS_VERSION), "cannot read the comparison defaults");
    return o;
}

rover_learner_options library_learner_defaults() {
    rover_learner_options o;
    check(rover_learner_options_init(&o, ROVER_LEARNER_OPTIONS_VERSION), "cannot read the learner defaults");
    return o;
}

std::vector<std::string> learner_algorithm_names() {
    std::vector<std::string> names;
    const char *n = nullptr;
    for (int a = 0; rover_learner_algorithm_name(a, &n) == ROVER_OK; ++a) names.push_back(n);
    if (names.empty()) throw RuntimeError("the library names no learner algorithm");
    return names;
}

std::string shown(double v) {
    for (int digits = 1; digits < 17; ++digits) {
        std::string s = strf("%.*g", digits, v);
        if (std::strtod(s.c_str(), nullptr) == v) return s;
    }
    return strf("%.17g", v);
}

std::string shown(std::uint64_t v) { return std::to_string(v); }

CLI::Option *add_params_option(CLI::App *sub, std::string &target) {
    return sub->add_option("--params", target, "Model parameter file (JSON); default: the built-in defaults")
        ->type_name("FILE")
        ->check(NonEmptyFile);
}

CLI::Option *add_seed_option(CLI::App *sub, std::uint64_t &target, const std::string &extra) {
    return sub->add_option("--seed", target, "Random seed, 0 to 2^64-1 (default: " + shown(target) + ")" + extra)
        ->type_name("N")
        ->transform(WholeNumber(0, UINT64_MAX));
}

CLI::Option *add_episodes_option(CLI::App *sub, std::uint64_t &target, const std::string &what, std::uint64_t min) {
    return sub->add_option("--episodes", target, what + " (default: " + shown(target) + ")")
        ->type_name("N")
        ->transform(WholeNumber(min, ROVER_MAX_EPISODES));
}

CLI::Option *add_threads_option(CLI::App *sub, std::uint32_t &target) {
    target = library_evaluate_defaults().threads;
    return sub->add_option("--threads", target,
                           "Evaluation threads, 0 to " + std::to_string(ROVER_MAX_THREADS) +
                               "; 0 = one per core (default: " + std::to_string(target) +
                               "). Results do not depend on it")
        ->type_name("N")
        ->transform(WholeNumber(0, ROVER_MAX_THREADS));
}

CLI::Option *add_format_option(CLI::App *sub, std::string &target, const std::vector<std::string> &allowed) {
    std::string list;
    for (const auto &a : allowed) list += (list.empty() ? "" : "|") + a;
    return sub->add_option("--format", target, "Output format: " + list + " (default: " + target + ")")
        ->type_name("FMT")
        ->check(OneOf(allowed));
}

CLI::Option *add_allow_mismatch_flag(CLI::App *sub, bool &target) {
    return sub->add_flag("--allow-model-mismatch", target,
                         "Accept a policy file made for a model with another fingerprint (prints a warning)");
}

}  // namespace rover_cli
