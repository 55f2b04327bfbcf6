// The policy argument lookahead:SET: the solver's lookahead policy
// (docs/solver.md, "The lower bound"), which no file can hold, made by a
// solve at the library's default grid and its value pass.
#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/experimental.h"

#include "common.hpp"
#include "solver_handle.hpp"

namespace rover_cli {

Policy make_lookahead_policy(const rover_model *model, const std::string &actions) {
    rover_solver_options o;
    check(rover_solver_options_init(&o, ROVER_SOLVER_OPTIONS_VERSION), "cannot read the solver defaults");
    o.actions = actions == "macro" ? ROVER_SOLVER_MACRO : ROVER_SOLVER_PRIMITIVE;
    rover_solver *raw = nullptr;
    check(rover_solver_create(&raw, model, &o), "cannot create the solver of lookahead:" + actions);
    Solver solver(raw);
    progress_line("lookahead:" + actions + ": solving and the value pass");
    check(rover_solver_run(solver.get(), nullptr, nullptr), "the solve of lookahead:" + actions + " failed");
    rover_policy *p = nullptr;
    check(rover_solver_lookahead_policy(solver.get(), &p), "cannot make the policy lookahead:" + actions);
    progress_done();
    return Policy(p);
}

}  // namespace rover_cli
