// Potential-based shaping (Ng, Harada & Russell 1999) with a solver's value
// as the potential. The potential is the Solution of the policy layer (its
// grid and arrival values), so the learners need nothing of src/solver.
#include <string>

#include "learn/learner.hpp"
#include "rover-mdp/common.h"
#include "util/error.hpp"

namespace rover {

void Learner::set_potential(SolutionPtr potential) {
    if (potential) {
        if (potential->model_fingerprint != model()->params.fingerprint()) {
            fail(ROVER_E_MISMATCH, "the potential's solve was made for another model (its model fingerprint differs "
                                   "from the learner's)");
        }
        const SolverGrid &g = potential->grid;
        const std::size_t cells = static_cast<std::size_t>(g.time_cells) * static_cast<std::size_t>(g.battery_cells) *
                                  static_cast<std::size_t>(g.storage_levels);
        // A loaded solution has been checked by its reader; this guards the
        // index of potential_of() against any other origin.
        if (g.time_cells < 1 || g.battery_cells < 1 || g.storage_levels < 1 || potential->arrival_value.size() != cells) {
            fail(ROVER_E_INVALID_ARGUMENT, "the potential's solution has " +
                                               std::to_string(potential->arrival_value.size()) + " values for " +
                                               std::to_string(cells) + " cells");
        }
    }
    potential_ = std::move(potential);
    phi_ = 0.0;
}

}  // namespace rover
