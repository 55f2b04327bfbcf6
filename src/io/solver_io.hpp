// The solver-policy file: a JSON header line and a binary payload
// (docs/solver.md, "The solver-policy file").
#pragma once

#include <cstdint>
#include <string>

#include "io/policy_io.hpp"
#include "policy/solution.hpp"

namespace rover::io {

inline constexpr const char *kSolverPolicyFormat = "rover-mdp/solver-policy";

void save_solution(const Solution &s, const Model &m, const std::string &path);

// Refuses (ROVER_E_LIMIT, with the size) a grid of this many cells whose
// file could not fit the size limit whatever its policy: its arrival values
// (8 bytes a cell) and, typed (K > 1 or rho > 0), its values per type (120
// bytes a cell) alone exceed it. Checked before a solve that will be saved.
void check_solution_fits(std::uint64_t cells, bool typed);

// True when the file starts with a solver-policy header (nothing else is read).
bool is_solution_file(const std::string &path);

SolutionPtr load_solution(const Model &m, const std::string &path, LoadOptions opt, LoadReport &report);

}  // namespace rover::io
