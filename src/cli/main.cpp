// rover-mdp: the command-line front end of the library. It uses only the
// public C API (include/rover-mdp); see docs/cli.md.
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>
#include <regex>
#include <sstream>

#include "commands.hpp"

namespace rover_cli {

const CLI::Validator NonEmptyFile(
    [](std::string &s) { return s.empty() ? std::string("expected a file name, got an empty string") : std::string(); },
    "", "non-empty file name");

CLI::Option *add_params_option(CLI::App *sub, std::string &target) {
    return sub->add_option("--params", target, "Model parameter file (JSON); default: the built-in defaults")
        ->type_name("FILE")
        ->check(NonEmptyFile);
}

CLI::Option *add_seed_option(CLI::App *sub, std::string &target, const std::string &extra) {
    return sub->add_option("--seed", target, "Random seed, 0 to 2^64-1 (default: " + target + ")" + extra)
        ->type_name("N");
}

CLI::Option *add_episodes_option(CLI::App *sub, std::string &target, const std::string &what) {
    return sub->add_option("--episodes", target, what + " (default: " + target + ")")->type_name("N");
}

CLI::Option *add_threads_option(CLI::App *sub, std::string &target) {
    return sub->add_option("--threads", target,
                           "Evaluation threads, 0 to " + std::to_string(ROVER_MAX_THREADS) +
                               "; 0 = one per core (default: 0). Results do not depend on it")
        ->type_name("N");
}

CLI::Option *add_format_option(CLI::App *sub, std::string &target, const std::vector<std::string> &allowed) {
    std::string list;
    for (const auto &a : allowed) list += (list.empty() ? "" : "|") + a;
    return sub->add_option("--format", target, "Output format: " + list + " (default: " + target + ")")
        ->type_name("FMT");
}

CLI::Option *add_allow_mismatch_flag(CLI::App *sub, bool &target) {
    return sub->add_flag("--allow-model-mismatch", target,
                         "Accept a policy file made for a model with another fingerprint (prints a warning)");
}

std::uint64_t parse_seed(const std::string &text) {
    return parse_uint("--seed", text, 0, UINT64_MAX);
}

std::uint64_t parse_episodes(const std::string &text, std::uint64_t min) {
    return parse_uint("--episodes", text, min, ROVER_MAX_EPISODES);
}

namespace {

// The subcommand being run ("policy show"), to prefix usage errors.
std::string g_subcommand;

// The deepest subcommand selected so far, as "policy show".
std::string selected_path(const CLI::App *app) {
    std::string path;
    const CLI::App *cur = app;
    for (;;) {
        auto subs = cur->get_subcommands();
        if (subs.empty()) break;
        cur = subs.front();
        path += (path.empty() ? "" : " ") + cur->get_name();
    }
    return path;
}

// CLI11's failure message, made to fit the one-line contract.
std::string failure_formatter(const CLI::App *app, const CLI::Error &e) {
    std::string msg = e.what();
    // CLI11's wordings, made plainer.
    std::smatch m;
    if (std::regex_match(msg, m, std::regex("(\\S+): 1 required (\\S+) missing"))) {
        msg = m[1].str() + ": a value (" + m[2].str() + ") is missing";
    } else if (std::regex_match(msg, m, std::regex("(\\S+): At Most 1 required but received \\d+"))) {
        msg = m[1].str() + ": given more than once";
    } else if (std::regex_match(msg, m, std::regex("The following arguments? (was|were) not expected: (.*)"))) {
        msg = "unknown option or unexpected argument: " + m[2].str();
    }
    std::string sub = selected_path(app);
    std::string line = (sub.empty() ? "" : sub + ": ") + msg + " (see 'rover-mdp " + (sub.empty() ? "" : sub + " ") +
                       "--help')";
    for (char &c : line) {
        if (c == '\n') c = ' ';
    }
    return "rover-mdp: error: " + line + "\n";
}

bool is_subcommand(const CLI::App &app, const std::string &name) {
    for (const CLI::App *s : app.get_subcommands([](const CLI::App *) { return true; })) {
        if (s->get_name() == name) return true;
    }
    return false;
}

// An unknown word where a subcommand is expected gets a clearer message
// than CLI11's "argument was not expected".
void check_subcommand_words(const CLI::App &app, int argc, char **argv) {
    const CLI::App *cur = &app;
    std::string path;
    for (int i = 1; i < argc; ++i) {
        std::string word = argv[i];
        if (!word.empty() && word[0] == '-') {
            // The top level has only --help and --version; subcommands' options are left to CLI11.
            if (cur == &app && word != "-h" && word != "--help" && word != "--version") {
                throw UsageError("unknown option " + rover_cli::quoted(word) + " before the subcommand (see 'rover-mdp --help')");
            }
            return;
        }
        if (word.empty()) return;
        auto subs = cur->get_subcommands([](const CLI::App *) { return true; });
        if (subs.empty()) return;  // positional arguments of a leaf subcommand
        if (!is_subcommand(*cur, word)) {
            throw UsageError("unknown subcommand '" + (path.empty() ? "" : path + " ") + word + "' (see 'rover-mdp " +
                             (path.empty() ? "" : path + " ") + "--help')");
        }
        cur = cur->get_subcommand(word);
        path += (path.empty() ? "" : " ") + word;
    }
}

int run(int argc, char **argv) {
    CLI::App app("rover-mdp " + std::string(rover_version_string()) +
                     ": planetary-rover MDP of Bernstein, Zilberstein, Washington & Bresina (2001)",
                 "rover-mdp");
    app.set_version_flag("--version", [] { return std::string("rover-mdp ") + rover_version_string(); },
                         "Print the library version and exit");
    app.failure_message(failure_formatter);
    app.require_subcommand(1);
    app.footer("Documentation: " ROVER_CLI_DOCDIR " (package rover-mdp-doc), docs/ in the source tree;\n"
               "'rover-mdp SUBCOMMAND --help' for a subcommand's options.");

    Action action;
    register_reproduce(app, action);
    register_thresholds(app, action);
    register_learn(app, action);
    register_evaluate(app, action);
    register_compare(app, action);
    register_policy(app, action);
    register_params(app, action);
    register_simulate(app, action);
    register_solve(app, action);
    register_sweep(app, action);
    CLI::App *experiment =
        app.add_subcommand("experiment", "Experiments: the learners against the optimum, the model variants");
    experiment->require_subcommand(1);
    register_experiment_learners(*experiment, action);
    register_experiment_variants(*experiment, action);
#ifdef ROVER_CLI_HAVE_CALIBRATE
    register_calibrate(app, action);
#endif

    if (argc <= 1) throw UsageError("no subcommand given (see 'rover-mdp --help')");
    check_subcommand_words(app, argc, argv);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError &e) {
        const std::string name = e.get_name();
        if (name == "CallForHelp" || name == "CallForAllHelp" || name == "CallForVersion") {
            app.exit(e, std::cout, std::cerr);
            std::cout.flush();
            if (!std::cout) throw RuntimeError("cannot write to standard output");
            return kExitOk;
        }
        std::ostringstream err;
        app.exit(e, std::cout, err);
        std::string text = err.str();
        if (text.empty()) text = failure_formatter(&app, e);
        // CLI11 quotes the offending argument: escape it, line by line.
        std::size_t start = 0;
        while (start < text.size()) {
            std::size_t end = text.find('\n', start);
            if (end == std::string::npos) end = text.size();
            std::fputs((sanitized(text.substr(start, end - start)) + "\n").c_str(), stderr);
            start = end + 1;
        }
        return kExitUsage;
    }
    if (!action) throw UsageError("no subcommand given (see 'rover-mdp --help')");
    g_subcommand = selected_path(&app);
    int rc = action();
    flush_stdout();
    return rc;
}

}  // namespace

}  // namespace rover_cli

namespace {

int main_inner(int argc, char **argv) {
    using namespace rover_cli;
    if (ROVER_CHECK_VERSION() != ROVER_OK) {
        print_error(std::string("incompatible library: ") + rover_last_error());
        return kExitRuntime;
    }
    try {
        return run(argc, argv);
    } catch (const UsageError &e) {
        print_error(g_subcommand.empty() ? std::string(e.what())
                                         : g_subcommand + ": " + e.what() + " (see 'rover-mdp " + g_subcommand + " --help')");
        return kExitUsage;
    } catch (const RuntimeError &e) {
        print_error(e.what());
        return kExitRuntime;
    } catch (const std::bad_alloc &) {
        print_error("out of memory");
        return kExitRuntime;
    } catch (const std::exception &e) {
        print_error(std::string("unexpected failure: ") + e.what());
        return kExitRuntime;
    }
}

}  // namespace

int main(int argc, char **argv) {
    // A handler above that cannot allocate its message (out of memory)
    // throws again; the command still ends with an error, not an abort.
    try {
        return main_inner(argc, argv);
    } catch (...) {
        std::fputs("rover-mdp: error: out of memory\n", stderr);
        return rover_cli::kExitRuntime;
    }
}
