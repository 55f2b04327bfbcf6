// "Did you mean" hints: the valid name nearest to a misspelt one, for every
// message that refuses a name (a subcommand, an option, a listed value).
#pragma once

#include <string>
#include <vector>

namespace rover_cli {

// The candidate nearest to `word` by edit distance (insertions, deletions,
// substitutions and swaps of two neighbours), if it is near enough to be a
// likely typo: at most one edit for a short word, a third of its length for
// a long one. Ties go to the earlier candidate; empty when none is near.
std::string nearest_name(const std::string &word, const std::vector<std::string> &candidates);

// "; did you mean 'x'?" for the nearest candidate, or "" when none is near.
std::string did_you_mean(const std::string &word, const std::vector<std::string> &candidates);

}  // namespace rover_cli
