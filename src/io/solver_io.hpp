// The solver-policy file: a JSON header line and a binary payload
// (docs/solver.md, "The solver-policy file").
#pragma once

#include <string>

#include "io/policy_io.hpp"
#include "policy/solution.hpp"

namespace rover::io {

inline constexpr const char *kSolverPolicyFormat = "rover-mdp/solver-policy";

void save_solution(const Solution &s, const Model &m, const std::string &path);

// True when the file starts with a solver-policy header (nothing else is read).
bool is_solution_file(const std::string &path);

SolutionPtr load_solution(const Model &m, const std::string &path, LoadOptions opt, LoadReport &report);

}  // namespace rover::io
