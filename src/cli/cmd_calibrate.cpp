// calibrate: option parsing for the lead's run_calibrate (calibrate.cpp).
// Compiled only when calibrate.cpp exists (ROVER_CLI_HAVE_CALIBRATE).
#include <memory>

#include "calibrate.hpp"
#include "commands.hpp"

namespace rover_cli {

namespace {

struct CalibrateText {
    std::string params;
    std::string out;
    std::string episodes;
    std::string iterations;
    std::string seed;
    std::string threads = "0";
    std::string format;
    std::string free;
    std::string room_thresholds;
    std::string room_min;
};

int run(const CalibrateText &t) {
    CalibrateOptions o;
    o.params_file = t.params;
    o.out_file = t.out;
    o.episodes = parse_episodes(t.episodes);
    o.iterations = parse_uint("--iterations", t.iterations, 1, 1000000000ULL);
    o.seed = parse_seed(t.seed);
    o.threads = parse_threads(t.threads);
    o.format = parse_format(t.format, {"table", "json"});
    o.free_parameters = t.free;
    o.room_thresholds.clear();
    for (const std::string &item : split_list(t.room_thresholds)) {
        o.room_thresholds.push_back(static_cast<int>(parse_uint("--room-thresholds", item, 0, 10)));
    }
    if (o.room_thresholds.size() != 6) {
        throw UsageError("--room-thresholds: expected 6 thresholds (one per 2-hour time bin), got " +
                         std::to_string(o.room_thresholds.size()));
    }
    o.room_min = parse_real("--room-min", t.room_min, 0.0, 1000.0);
    if (!o.out_file.empty()) check_writable("--out", o.out_file);
    return run_calibrate(o);
}

}  // namespace

void register_calibrate(CLI::App &app, Action &action) {
    auto t = std::make_shared<CalibrateText>();
    const CalibrateOptions defaults;
    t->episodes = std::to_string(defaults.episodes);
    t->iterations = std::to_string(defaults.iterations);
    t->seed = std::to_string(defaults.seed);
    t->format = defaults.format;
    for (int v : defaults.room_thresholds) t->room_thresholds += (t->room_thresholds.empty() ? "" : ",") + std::to_string(v);
    t->room_min = "6";  // CalibrateOptions::room_min
    CLI::App *sub = app.add_subcommand("calibrate", "Fit the model's parameters to the paper's Table 2");
    sub->add_option("--params", t->params, "Starting parameter file (JSON); default: the built-in defaults")
        ->type_name("FILE")
        ->check(NonEmptyFile);
    sub->add_option("--out", t->out, "Where to write the fitted parameters; default: print only")
        ->type_name("FILE")
        ->check(NonEmptyFile);
    add_episodes_option(sub, t->episodes, "Episodes per threshold per candidate, 1 to " +
                                              std::to_string(ROVER_MAX_EPISODES));
    sub->add_option("--iterations", t->iterations, "Candidates tried, 1 to 1000000000 (default: " + t->iterations + ")")
        ->type_name("N");
    sub->add_option("--free", t->free,
                    "Comma-separated parameters the search moves (reward_per_picture and reward_spectrometer set the "
                    "additive reward table); default: the documented set")
        ->type_name("LIST");
    sub->add_option("--room-thresholds", t->room_thresholds,
                    "Thresholds per time bin (6 bins, comma-separated, 0 to 10) of the time-varying policy that must "
                    "beat every constant threshold (default: " + t->room_thresholds + ")")
        ->type_name("LIST");
    sub->add_option("--room-min", t->room_min,
                    "How much that policy must beat the best threshold by, 0 to 1000; 0 turns the requirement off "
                    "(default: " + t->room_min + ")")
        ->type_name("X");
    add_seed_option(sub, t->seed);
    add_threads_option(sub, t->threads);
    add_format_option(sub, t->format, {"table", "json"});
    sub->callback([t, &action] { action = [t] { return run(*t); }; });
}

}  // namespace rover_cli
