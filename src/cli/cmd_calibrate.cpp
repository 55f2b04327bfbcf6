// calibrate: the options of run_calibrate (calibrate.cpp), typed and bound to
// CalibrateOptions, whose members are the defaults --help shows.
// Compiled only when calibrate.cpp exists (ROVER_CLI_HAVE_CALIBRATE).
#include <algorithm>
#include <memory>

#include "calibrate.hpp"
#include "commands.hpp"

namespace rover_cli {

namespace {

constexpr std::size_t kRoomBins = 6;  // the paper's 2-hour time bins

// --room-thresholds: exactly 6 comma-separated thresholds 0..10.
std::vector<int> parse_room_thresholds(const std::string &text) {
    std::vector<int> v;
    for (const std::string &item : split_list(text)) {
        std::uint64_t k = 0;
        const std::string problem = uint_problem(item, 0, 10, k);
        if (!problem.empty()) throw CLI::ValidationError("--room-thresholds", problem);
        v.push_back(static_cast<int>(k));
    }
    if (v.size() != kRoomBins) {
        throw CLI::ValidationError("--room-thresholds", "expected 6 thresholds (one per 2-hour time bin), got " +
                                                            std::to_string(v.size()));
    }
    return v;
}

int run(const CalibrateOptions &o) {
    if (!o.out_file.empty()) check_writable("--out", o.out_file);
    return run_calibrate(o);
}

}  // namespace

void register_calibrate(CLI::App &app, Action &action) {
    auto o = std::make_shared<CalibrateOptions>();
    std::string room;
    for (int v : o->room_thresholds) room += (room.empty() ? "" : ",") + std::to_string(v);
    CLI::App *sub = app.add_subcommand("calibrate", "Fit the model's parameters to the paper's Table 2");
    sub->add_option("--params", o->params_file, "Starting parameter file (JSON); default: the built-in defaults")
        ->type_name("FILE")
        ->check(NonEmptyFile);
    sub->add_option("--out", o->out_file, "Where to write the fitted parameters; default: print only")
        ->type_name("FILE")
        ->check(NonEmptyFile);
    add_episodes_option(sub, o->episodes, "Episodes per threshold per candidate, 1 to " +
                                              std::to_string(ROVER_MAX_EPISODES));
    sub->add_option("--iterations", o->iterations,
                    "Candidates tried, 1 to 1000000000 (default: " + shown(o->iterations) + ")")
        ->type_name("N")
        ->transform(WholeNumber(1, 1000000000ULL));
    sub->add_option("--free", o->free_parameters,
                    "Comma-separated parameters the search moves (reward_per_picture and reward_spectrometer set the "
                    "additive reward table); default: the documented set")
        ->type_name("LIST")
        ->check(CLI::Validator(
            [](std::string &text) {
                if (text.empty()) return std::string("expected parameter names, got an empty string");
                std::vector<std::string> seen;
                for (const std::string &n : split_list(text)) {
                    if (n.empty()) continue;  // "a,,b" and a trailing comma are accepted
                    if (std::find(seen.begin(), seen.end(), n) != seen.end()) return name(n) + " is given twice";
                    seen.push_back(n);
                }
                return std::string();
            },
            "", "parameter list"));
    sub->add_option_function<std::string>(
           "--room-thresholds", [o](const std::string &text) { o->room_thresholds = parse_room_thresholds(text); },
           "Thresholds per time bin (6 bins, comma-separated, 0 to 10) of the time-varying policy that must "
           "beat every constant threshold (default: " + room + ")")
        ->type_name("LIST");
    sub->add_option("--room-min", o->room_min,
                    "How much that policy must beat the best threshold by, 0 to 1000; 0 turns the requirement off "
                    "(default: " + shown(o->room_min) + ")")
        ->type_name("X")
        ->transform(RealNumber(0.0, 1000.0));
    add_seed_option(sub, o->seed);
    add_threads_option(sub, o->threads);
    add_format_option(sub, o->format, {"table", "json"});
    sub->callback([o, &action] { action = [o] { return run(*o); }; });
}

}  // namespace rover_cli
