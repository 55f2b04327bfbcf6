// The policy kinds of a sweep file (docs/sweep.md, "Policy specs"): their
// parsers (the registry of sweep.hpp), the check of each before anything
// runs, and the building of a cell's policy.
#pragma once

#include <memory>
#include <string>

#include "sweep.hpp"

namespace rover_sweep {

struct PolicyDeleter {
    void operator()(rover_policy *p) const { rover_policy_destroy(p); }
};
using Policy = std::unique_ptr<rover_policy, PolicyDeleter>;

// The string and object forms of a policy spec, at `pointer` (/policies/i).
void parse_policy(const json &v, const std::string &pointer, PolicySpec &out);

// Relative file names of the spec (a policy file, a learner's warm start and
// potential files) made relative to the sweep file's folder.
void resolve_paths(PolicySpec &ps, const std::string &base_dir);

// Everything of the policy that can be checked on the base model without
// running it (files loaded, learner and solver created); a problem is a
// SpecError at `pointer`.
void validate_policy(const PolicySpec &ps, const rover_model *base, const std::string &source,
                     const std::string &pointer);

// The cell's policy on the cell's model, learned or solved if asked (with
// `threads` for a solve); adds the kind's fields to the results line
// (learn_seed; upper and, after the evaluation, lower).
Policy make_policy(const PolicySpec &ps, const rover_model *model, const Cell &cell, std::uint32_t threads,
                   json &line, const std::string &where);

}  // namespace rover_sweep
