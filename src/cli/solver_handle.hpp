// The RAII handle of the experimental solver, for the subcommands that use
// it (solve, reproduce, experiment learners and variants): one definition
// beside common.hpp's handles of the stable API.
#pragma once

#if !defined(ROVER_MDP_EXPERIMENTAL)
#error "define ROVER_MDP_EXPERIMENTAL before including rover-mdp headers"
#endif

#include <memory>

#include "rover-mdp/experimental.h"

namespace rover_cli {

struct SolverDeleter { void operator()(rover_solver *p) const { rover_solver_destroy(p); } };
using Solver = std::unique_ptr<rover_solver, SolverDeleter>;

}  // namespace rover_cli
