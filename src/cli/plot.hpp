// The matplotlib scripts behind --plot (sweep, experiment learners,
// experiment variants): run with Debian's /usr/bin/python3, which has
// python3-matplotlib, in a child process, so that the command itself needs
// no Python.
#pragma once

#include <string>
#include <vector>

#include "output.hpp"

namespace rover_cli {

// The script: the path in $env_var (a source tree's scripts/ copy), else
// `installed` if it exists; otherwise a RuntimeError naming both, so that a
// long run can refuse before it starts.
std::string plot_script(const char *env_var, const std::string &installed);

// Runs /usr/bin/python3 SCRIPT ARGS... and waits; a RuntimeError if it could
// not run or did not exit with 0.
void run_plot_script(const std::string &script, const std::vector<std::string> &args);

// Before the work of `--plot DIR`: DIR created (an empty name is a
// UsageError) and DIR/<name>.json and DIR/<name>.png checked as every save
// destination is (check_writable); returns the JSON document's path.
std::string check_plot_dir(const std::string &dir, const std::string &name);

// --plot DIR of an experiment: creates DIR, writes the experiment's JSON
// document to DIR/<name>.json and runs `script <name> DIR/<name>.json
// DIR/<name>.png`.
void plot_experiment(const std::string &script, const std::string &dir, const std::string &name, const ojson &doc);

}  // namespace rover_cli
