// The command's progress layer: --progress and --quiet on every subcommand,
// and the callbacks that feed a progress meter (src/util/progress.hpp: the
// line, its pace and its estimate of the time left) from the library's
// progress reports.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "../util/progress.hpp"

namespace rover_cli {

using ProgressMeter = rover::util::progress::Meter;

// Adds --progress and --quiet to every subcommand that runs something (the
// leaves of the tree), so that no command lacks them.
void add_progress_flags(CLI::App &app);
// After parsing: the mode the flags ask for.
void apply_progress_flags();

// Whether progress is shown (a terminal, or --progress; never with --quiet).
bool progress_enabled();

// rover_solver_run's callback: user_data is a ProgressMeter whose total is 1.
int solver_progress(double fraction, void *meter) noexcept;

}  // namespace rover_cli
