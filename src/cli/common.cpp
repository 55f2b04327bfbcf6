#include "common.hpp"

#define ROVER_MDP_EXPERIMENTAL
#include "rover-mdp/progress.h"

#include <unistd.h>

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstdlib>
#include <cstring>
#include <cctype>
#include <limits>
#include <mutex>

#include "../util/escape.hpp"
#include "../util/progress.hpp"
#include "../util/save_path.hpp"

namespace rover_cli {

namespace {

std::string one_line(std::string s) {
    for (char &c : s) {
        if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    }
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

std::string vstrf(const char *fmt, va_list ap) {
    va_list copy;
    va_copy(copy, ap);
    int n = std::vsnprintf(nullptr, 0, fmt, copy);
    va_end(copy);
    if (n < 0) return std::string();
    std::string s(static_cast<std::size_t>(n) + 1, '\0');
    std::vsnprintf(s.data(), s.size(), fmt, ap);
    s.resize(static_cast<std::size_t>(n));
    return s;
}


}  // namespace

namespace {

// One line, control and non-UTF-8 bytes escaped (a message may quote a
// hostile file's content); a fixed text if even that cannot be allocated.
void print_line(const char *kind, const std::string &message) noexcept {
    std::lock_guard<std::mutex> lock(rover::util::progress::line().mutex);
    rover::util::progress::erase_locked();
    try {
        std::fprintf(stderr, "rover-mdp: %s: %s\n", kind, rover::util::sanitize(one_line(message)).c_str());
    } catch (...) {
        std::fprintf(stderr, "rover-mdp: %s: (out of memory while formatting the message)\n", kind);
    }
    std::fflush(stderr);
}

}  // namespace

void print_error(const std::string &message) { print_line("error", message); }

void print_warning(const std::string &message) { print_line("warning", message); }

std::string name(const std::string &s) { return rover::util::escape(s); }

std::string quoted(const std::string &s) { return rover::util::quote(s); }

std::string sanitized(const std::string &s) { return rover::util::sanitize(s); }

void check_writable(const std::string &option, const std::string &path) {
    rover::util::PathCheck c = rover::util::check_save_path(path);
    if (c.problem == rover::util::PathProblem::invalid) throw UsageError(option + ": " + c.message);
    if (!c) throw RuntimeError(option + ": " + c.message + " (checked before starting; nothing was run)");
}

void check(int rc, const std::string &what) {
    if (rc == ROVER_OK) return;
    throw RuntimeError(what + ": " + rover_last_error() + " (" + rover_status_name(rc) + ")");
}

// --- parsing ----------------------------------------------------------------

std::string uint_problem(const std::string &text, std::uint64_t lo, std::uint64_t hi, std::uint64_t &value) {
    const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    const std::string malformed = quoted(text) + " is not a whole number (expected one in " + range + ")";
    const std::string out_of_range = name(text) + " is outside the allowed range " + range;
    std::size_t i = 0;
    if (text.empty()) return malformed;
    if (text[0] == '-') {
        // A negative whole number is well formed but out of range.
        std::size_t j = 1;
        while (j < text.size() && text[j] >= '0' && text[j] <= '9') ++j;
        if (j > 1 && j == text.size()) return out_of_range;
        return malformed;
    }
    bool overflow = false;
    std::uint64_t v = 0;
    const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
    std::size_t digits = 0;
    for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, ++digits) {
        unsigned d = static_cast<unsigned>(text[i] - '0');
        if (v > (max - d) / 10) overflow = true;
        else v = v * 10 + d;
    }
    if (digits == 0) return malformed;
    if (i < text.size()) {
        if (text[i] != 'e' && text[i] != 'E') return malformed;
        ++i;
        std::size_t exp_digits = 0;
        std::uint64_t e = 0;
        for (; i < text.size() && text[i] >= '0' && text[i] <= '9'; ++i, ++exp_digits) {
            if (e < 1000) e = e * 10 + static_cast<unsigned>(text[i] - '0');
        }
        if (exp_digits == 0 || i < text.size()) return malformed;
        for (std::uint64_t k = 0; k < e && v != 0 && !overflow; ++k) {
            if (v > max / 10) overflow = true;
            else v *= 10;
        }
    }
    if (overflow || v < lo || v > hi) return out_of_range;
    value = v;
    return std::string();
}

std::string int_problem(const std::string &text, std::int64_t lo, std::int64_t hi, std::int64_t &value) {
    const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    std::size_t i = (!text.empty() && (text[0] == '-' || text[0] == '+')) ? 1 : 0;
    if (i == text.size()) return quoted(text) + " is not a whole number (expected one in " + range + ")";
    for (std::size_t j = i; j < text.size(); ++j) {
        if (text[j] < '0' || text[j] > '9') {
            return quoted(text) + " is not a whole number (expected one in " + range + ")";
        }
    }
    errno = 0;
    long long v = std::strtoll(text.c_str(), nullptr, 10);
    if (errno == ERANGE || v < lo || v > hi) return name(text) + " is outside the allowed range " + range;
    value = v;
    return std::string();
}

std::string real_problem(const std::string &text, double lo, double hi, bool lo_open, bool hi_open, double &value) {
    auto fmt = [](double x) { return strf("%.17g", x); };
    std::string range;
    if (!(std::isinf(lo) && std::isinf(hi))) {
        range = std::string(lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_open ? ")" : "]");
    }
    const std::string expected = range.empty() ? "" : " (expected one in " + range + ")";
    if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return quoted(text) + " is not a number" + expected;
    char *end = nullptr;
    errno = 0;
    double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end != '\0') return quoted(text) + " is not a number" + expected;
    // ERANGE also reports an underflow (1e-320 reads as a subnormal, 1e-400
    // as 0): the value is then exact enough and checked against the range;
    // only an overflow (HUGE_VAL) is "not finite".
    if (!std::isfinite(v) || (errno == ERANGE && std::fabs(v) == HUGE_VAL)) {
        return name(text) + " is not a finite number" + expected;
    }
    bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok) return name(text) + " is outside the allowed range " + range;
    value = v;
    return std::string();
}

std::uint64_t parse_uint(const std::string &option, const std::string &text, std::uint64_t lo, std::uint64_t hi) {
    std::uint64_t v = 0;
    const std::string problem = uint_problem(text, lo, hi, v);
    if (!problem.empty()) throw UsageError(option + ": " + problem);
    return v;
}

std::int64_t parse_int(const std::string &option, const std::string &text, std::int64_t lo, std::int64_t hi) {
    std::int64_t v = 0;
    const std::string problem = int_problem(text, lo, hi, v);
    if (!problem.empty()) throw UsageError(option + ": " + problem);
    return v;
}

double parse_real(const std::string &option, const std::string &text, double lo, double hi, bool lo_open,
                  bool hi_open) {
    double v = 0.0;
    const std::string problem = real_problem(text, lo, hi, lo_open, hi_open, v);
    if (!problem.empty()) throw UsageError(option + ": " + problem);
    return v;
}

std::vector<std::string> split_list(const std::string &text) {
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
        std::size_t end = text.find(',', start);
        out.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
        if (end == std::string::npos) return out;
        start = end + 1;
    }
}

// --- handles ----------------------------------------------------------------

Model load_model(const std::string &path) {
    rover_model *m = nullptr;
    if (path.empty()) {
        check(rover_model_create(&m), "cannot create the default model");
    } else {
        check(rover_model_create_from_file(&m, path.c_str()), "cannot load the parameter file " + quoted(path));
    }
    return Model(m);
}

Policy make_threshold_policy(int threshold) {
    rover_policy *p = nullptr;
    check(rover_policy_create_threshold(&p, threshold), "cannot create the threshold policy");
    return Policy(p);
}

Policy load_policy_file(const rover_model *model, const std::string &path, bool allow_mismatch) {
    rover_policy *p = nullptr;
    rover_clear_error();
    check(rover_policy_load(&p, model, path.c_str(), allow_mismatch ? ROVER_LOAD_ALLOW_MODEL_MISMATCH : 0u),
          "cannot load the policy file " + quoted(path));
    std::string warning = rover_last_error();
    if (!warning.empty()) print_warning(warning);
    return Policy(p);
}

PolicySpec parse_policy_spec(const std::string &option, const std::string &text) {
    PolicySpec s;
    s.text = name(text);  // for display; path keeps the bytes
    const std::string prefix = "threshold:", lookahead = "lookahead:";
    if (text.compare(0, prefix.size(), prefix) == 0) {
        s.is_threshold = true;
        s.threshold = static_cast<int>(parse_uint(option + " threshold:K", text.substr(prefix.size()), 0, 10));
    } else if (text.compare(0, lookahead.size(), lookahead) == 0) {
        s.lookahead = text.substr(lookahead.size());
        if (s.lookahead != "macro" && s.lookahead != "primitive") {
            throw UsageError(option + ": expected lookahead:macro or lookahead:primitive, got " + quoted(text));
        }
    } else {
        if (text.empty()) {
            throw UsageError(option + ": expected a policy file, threshold:K or lookahead:SET, got an empty string");
        }
        s.path = text;
    }
    return s;
}

void refuse_policy_spec_as_file(const std::string &option, const std::string &text,
                                const std::string &threshold_option) {
    const std::string prefix = "threshold:";
    if (text.compare(0, prefix.size(), prefix) != 0 || access(text.c_str(), F_OK) == 0) return;
    const std::string k = text.substr(prefix.size());
    throw UsageError(option + ": " + quoted(text) + " is a threshold policy, not a file; give " + threshold_option +
                     " " + (k.empty() ? "K" : name(k)) + " instead");
}

Policy make_policy(const rover_model *model, const PolicySpec &spec, bool allow_mismatch) {
    if (spec.is_threshold) return make_threshold_policy(spec.threshold);
    if (!spec.lookahead.empty()) return make_lookahead_policy(model, spec.lookahead);
    return load_policy_file(model, spec.path, allow_mismatch);
}

double model_param(const rover_model *model, const char *name) {
    double v = 0.0;
    check(rover_model_get(model, name, &v), std::string("cannot read parameter ") + name);
    return v;
}

std::string model_fingerprint_hex(const rover_model *model) {
    std::uint64_t fp = 0;
    check(rover_model_fingerprint(model, &fp), "cannot compute the model fingerprint");
    return strf("%016" PRIx64, fp);
}

namespace {

struct EvalReport {
    rover::util::progress::Meter *meter;
    double base;
};

// Called through the C API from the evaluation's threads, one call at a time.
int on_eval_progress(uint64_t done, uint64_t, void *user_data) noexcept try {
    auto *r = static_cast<EvalReport *>(user_data);
    r->meter->update(r->base + static_cast<double>(done));
    return 0;
} catch (...) {
    return 0;
}

}  // namespace

rover_summary evaluate(const rover_model *model, const rover_policy *policy, std::uint64_t episodes,
                       std::uint64_t seed, std::uint32_t threads, rover::util::progress::Meter *meter, double base) {
    rover_summary s{};
    if (meter == nullptr || !rover::util::progress::enabled()) {
        check(rover_evaluate(model, policy, episodes, seed, threads, &s, nullptr, 0), "evaluation failed");
        return s;
    }
    // The same episodes and result as rover_evaluate(), bit for bit, with a report per block.
    rover_evaluate_options o = ROVER_EVALUATE_OPTIONS_INIT;
    o.seed = seed;
    o.threads = threads;
    EvalReport report{meter, base};
    check(rover_evaluate_progress(model, policy, episodes, &o, on_eval_progress, &report, &s), "evaluation failed");
    return s;
}

const char *const kDegenerateNote =
    "both samples have zero variance: the t statistic is undefined; p = 1 if the means are equal, 0 if they differ";

rover_ttest_result ttest(const rover_summary &a, const rover_summary &b, int kind, double confidence,
                         bool &degenerate) {
    rover_ttest_result r{};
    degenerate = false;
    if (a.sd == 0.0 && b.sd == 0.0 && a.episodes >= 2 && b.episodes >= 2) {
        degenerate = true;
        r.a = a;
        r.b = b;
        r.difference = a.mean - b.mean;
        r.t = std::nan("");
        r.df = kind == ROVER_TTEST_WELCH ? std::nan("")
                                         : static_cast<double>(a.episodes) + static_cast<double>(b.episodes) - 2.0;
        r.p_value = r.difference == 0.0 ? 1.0 : 0.0;
        r.ci_low = r.ci_high = r.difference;
        r.confidence = confidence;
        return r;
    }
    check(rover_ttest_summary(&a, &b, kind, confidence, &r), "t-test failed");
    return r;
}

std::vector<int> policy_thresholds(const rover_policy *policy) {
    std::size_t states = 0;
    check(rover_policy_state_count(policy, &states), "cannot read the policy");
    std::vector<int32_t> th(states / ROVER_IMPORTANCE_LEVELS + 1);
    std::size_t n = 0;
    check(rover_policy_thresholds(policy, th.data(), th.size(), &n), "cannot compute the policy's thresholds");
    return std::vector<int>(th.begin(), th.begin() + static_cast<std::ptrdiff_t>(n));
}

// --- output -----------------------------------------------------------------

void out(const std::string &text) { std::fwrite(text.data(), 1, text.size(), stdout); }

void outf(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    std::string s = vstrf(fmt, ap);
    va_end(ap);
    out(s);
}

std::string strf(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    std::string s = vstrf(fmt, ap);
    va_end(ap);
    return s;
}

void flush_stdout() {
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
        throw RuntimeError(std::string("cannot write to standard output: ") + std::strerror(errno));
    }
}

std::string join(const std::vector<int> &v, const char *sep) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (i) s += sep;
        s += std::to_string(v[i]);
    }
    return s;
}

// --- progress ---------------------------------------------------------------

void progress_line(const std::string &text) { rover::util::progress::show(text); }

void progress_done() { rover::util::progress::clear(); }

}  // namespace rover_cli
