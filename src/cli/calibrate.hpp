// `rover-mdp calibrate`: the reproducible search that fits the model's
// parameters to the paper's Table 2. A client of the public C API only.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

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
    // Room for the learner (docs/reproduction.md): a fixed policy whose
    // threshold varies with the time of day (one threshold per time bin of the
    // paper's abstraction, comma-separated) must beat the best constant
    // threshold by at least `room_min`; 0 turns the term off.
    std::vector<int> room_thresholds = {1, 3, 5, 4, 1, 1};
    double room_min = 6.0;
};

// Runs the search and prints the fit; returns a process exit code
// (0 success, 1 runtime or input error).
int run_calibrate(const CalibrateOptions &options);

}  // namespace rover_cli
