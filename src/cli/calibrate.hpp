// `rover-mdp calibrate`: the reproducible search that fits the model's
// parameters to the paper's Table 2. A client of the public C API only.
#pragma once

#include <cstdint>
#include <string>

namespace rover_cli {

struct CalibrateOptions {
    std::string params_file;       // starting point; empty: the built-in defaults
    std::string out_file;          // where to write the fitted parameters; empty: stdout only
    std::uint64_t episodes = 10000;  // episodes per threshold per candidate
    std::uint64_t iterations = 1500; // candidates tried
    std::uint64_t seed = 2001;
    unsigned threads = 0;          // 0: one per core
    std::string format = "table";  // table | json
    // Comma-separated names of the parameters the search moves ("reward_scale"
    // scales the whole reward table); empty: the documented default set.
    std::string free_parameters;
};

// Runs the search and prints the fit; returns a process exit code
// (0 success, 1 runtime or input error).
int run_calibrate(const CalibrateOptions &options);

}  // namespace rover_cli
