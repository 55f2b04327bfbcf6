#include "progress.hpp"

#include "common.hpp"

namespace rover_cli {

namespace {

bool g_progress = false, g_quiet = false;

void add_flags(CLI::App *sub) {
    sub->add_flag("--progress", g_progress,
                  "Show progress with an estimate of the time left on standard error even when it is not a terminal "
                  "(a line every 5 s)");
    sub->add_flag("--quiet", g_quiet, "Show no progress (errors and warnings are still printed)");
}

void add_to_leaves(CLI::App *app) {
    auto subs = app->get_subcommands([](const CLI::App *) { return true; });
    if (subs.empty()) {
        add_flags(app);
        return;
    }
    for (CLI::App *s : subs) add_to_leaves(s);
}

}  // namespace

void add_progress_flags(CLI::App &app) {
    for (CLI::App *s : app.get_subcommands([](const CLI::App *) { return true; })) add_to_leaves(s);
}

void apply_progress_flags() {
    using rover::util::progress::Mode;
    if (g_progress && g_quiet) throw UsageError("--progress and --quiet ask for opposite things: give one");
    rover::util::progress::set_mode(g_quiet ? Mode::never : g_progress ? Mode::always : Mode::automatic);
}

bool progress_enabled() { return rover::util::progress::enabled(); }

int solver_progress(double fraction, void *meter) noexcept try {
    static_cast<ProgressMeter *>(meter)->update(fraction);
    return 0;
} catch (...) {
    return 0;
}

}  // namespace rover_cli
