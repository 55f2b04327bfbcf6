// rover-mdp: the command-line front end of the library. It uses only the
// public C API (include/rover-mdp); see docs/cli.md.
#include <cstdio>
#include <cstring>
#include <iostream>
#include <new>

#include "commands.hpp"
#include "suggest.hpp"

namespace rover_cli {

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

// Every spelling of the options of a subcommand ("--episodes", "-h").
std::vector<std::string> option_spellings(const CLI::App *app) {
    std::vector<std::string> names;
    for (const CLI::Option *opt : app->get_options()) {
        for (const std::string &n : opt->get_lnames()) names.push_back("--" + n);
        for (const std::string &n : opt->get_snames()) names.push_back("-" + n);
    }
    return names;
}

// The one line of a parse error. Two of CLI11's errors get plainer words,
// found from the exception's type and the parser's state (the words left
// over, with the nearest option to a misspelt one; the option given more
// than once); every other error keeps CLI11's own message, which names the
// option ("--b is required", "--episodes: 1 required N missing", a
// validator's "--episodes: ..." message).
std::string parse_error_line(const CLI::App *app, const CLI::ParseError &e) {
    std::string msg = e.what();
    const CLI::App *leaf = app;
    while (!leaf->get_subcommands().empty()) leaf = leaf->get_subcommands().front();
    if (dynamic_cast<const CLI::ExtrasError *>(&e) != nullptr) {
        const std::vector<std::string> left = app->remaining(true);
        std::string words;
        for (const std::string &w : left) words += (words.empty() ? "" : " ") + w;
        if (!left.empty() && left.front().size() > 1 && left.front()[0] == '-') {
            const std::string word = left.front().substr(0, left.front().find('='));
            msg = "unknown option " + quoted(word) + did_you_mean(word, option_spellings(leaf));
        } else if (!words.empty()) {
            msg = "unknown option or unexpected argument: " + words;
        }
    } else if (dynamic_cast<const CLI::ArgumentMismatch *>(&e) != nullptr) {
        for (const CLI::Option *opt : leaf->get_options()) {
            if (opt->get_items_expected_max() == 1 && opt->count() > 1) {
                msg = opt->get_name() + ": given more than once";
                break;
            }
        }
    }
    const std::string sub = selected_path(app);
    return (sub.empty() ? "" : sub + ": ") + msg + " (see 'rover-mdp " + (sub.empty() ? "" : sub + " ") + "--help')";
}

std::vector<std::string> subcommand_names(const CLI::App &app) {
    std::vector<std::string> names;
    for (const CLI::App *s : app.get_subcommands([](const CLI::App *) { return true; })) names.push_back(s->get_name());
    return names;
}

bool is_subcommand(const CLI::App &app, const std::string &name) {
    for (const std::string &s : subcommand_names(app)) {
        if (s == name) return true;
    }
    return false;
}

// "; did you mean 'policy show'?": the nearest subcommand, with its path.
std::string suggest_subcommand(const std::string &path, const std::string &word, const std::vector<std::string> &names) {
    const std::string n = nearest_name(word, names);
    return n.empty() ? std::string() : "; did you mean " + quoted((path.empty() ? "" : path + " ") + n) + "?";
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
                throw UsageError("unknown option " + rover_cli::quoted(word) + " before the subcommand" +
                                 did_you_mean(word, {"--help", "--version"}) + " (see 'rover-mdp --help')");
            }
            return;
        }
        if (word.empty()) return;
        auto subs = cur->get_subcommands([](const CLI::App *) { return true; });
        if (subs.empty()) return;  // positional arguments of a leaf subcommand
        if (!is_subcommand(*cur, word)) {
            throw UsageError("unknown subcommand " + quoted((path.empty() ? "" : path + " ") + word) +
                             suggest_subcommand(path, word, subcommand_names(*cur)) + " (see 'rover-mdp " +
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
    register_benchmark(app, action);
    register_sweep(app, action);
    CLI::App *experiment =
        app.add_subcommand("experiment", "Experiments: the learners against the optimum, the model variants");
    experiment->require_subcommand(1);
    register_experiment_learners(*experiment, action);
    register_experiment_variants(*experiment, action);
#ifdef ROVER_CLI_HAVE_CALIBRATE
    register_calibrate(app, action);
#endif
    add_progress_flags(app);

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
        // print_error() escapes the words CLI11 quotes and keeps one line.
        print_error(parse_error_line(&app, e));
        return kExitUsage;
    }
    if (!action) throw UsageError("no subcommand given (see 'rover-mdp --help')");
    g_subcommand = selected_path(&app);
    apply_progress_flags();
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
