// Versioned JSON files for policies and learners (docs/formats.md).
#pragma once

#include <memory>
#include <string>

#include "learn/learner.hpp"
#include "policy/policy.hpp"

namespace rover::io {

struct LoadOptions {
    bool allow_model_mismatch = false;
};

// What a successful load has to report: a mismatch that was allowed
// (warning empty otherwise), and the fingerprints compared.
struct LoadReport {
    std::string warning;
    bool model_mismatch = false;
    std::uint64_t file_fingerprint = 0;  // 0 when the file's is not 16 hex digits
    std::uint64_t model_fingerprint = 0;
};

void save_policy(const Policy &p, const Model &m, const std::string &path);
Policy load_policy(const Model &m, const std::string &path, LoadOptions opt, LoadReport &report);

void save_learner(const Learner &l, const std::string &path);
std::unique_ptr<Learner> load_learner(const ModelPtr &m, const std::string &path, LoadOptions opt,
                                      LoadReport &report);

std::string fingerprint_hex(std::uint64_t fp);

}  // namespace rover::io
