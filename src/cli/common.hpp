// Shared helpers of the rover-mdp command: errors and exit codes, strict
// number parsing, RAII handles over the public C API, output and progress.
// The command is a client of the public C API only (include/rover-mdp).
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rover-mdp/rover.h"

namespace rover::util::progress {
class Meter;
}

namespace rover_cli {

using ojson = nlohmann::ordered_json;

// Exit codes of the command.
constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;  // bad input file, failed write, library failure
constexpr int kExitUsage = 2;    // unknown subcommand or option, malformed or out-of-range value

// A usage error: exit code 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// A runtime or input error: exit code 1.
struct RuntimeError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The one line printed for every failure: "rover-mdp: error: <message>".
// Newlines in the message are folded into spaces so it stays one line.
void print_error(const std::string &message);
void print_warning(const std::string &message);

// Names are bytes (src/util/escape.hpp): name() is the escaped form to put
// in JSON output or a table, quoted() the 'escaped' form messages use.
std::string name(const std::string &s);
std::string quoted(const std::string &s);
// Text that may already hold escapes: control and non-UTF-8 bytes escaped.
std::string sanitized(const std::string &s);

// Before long work: refuses a destination a save could not write now (an
// empty path: UsageError; a device, FIFO or directory in its place, a
// missing or unwritable directory: RuntimeError), so that an hour of
// learning is not lost to a typo. The save itself stays atomic at the end.
void check_writable(const std::string &option, const std::string &path);

// Throws RuntimeError("<what>: <rover_last_error()>") when rc is not ROVER_OK.
void check(int rc, const std::string &what);

// --- strict number parsing ----------------------------------------------

// The checks behind the typed options (options.hpp) and the list items some
// options hold: each returns an empty string and sets `value`, or returns
// the problem (without the option's name) and leaves `value` alone.
// A whole number in [lo, hi]: decimal digits, optionally with a decimal
// exponent ("1e6"). Anything else ("-5", "1.5", "12x", "") is malformed.
std::string uint_problem(const std::string &text, std::uint64_t lo, std::uint64_t hi, std::uint64_t &value);
// A signed whole number in [lo, hi].
std::string int_problem(const std::string &text, std::int64_t lo, std::int64_t hi, std::int64_t &value);
// A finite real number in the given interval; open ends excluded.
std::string real_problem(const std::string &text, double lo, double hi, bool lo_open, bool hi_open, double &value);

// The same, throwing UsageError("<option>: <problem>"): for the items of a
// list option (--abstraction, --room-thresholds).
std::uint64_t parse_uint(const std::string &option, const std::string &text, std::uint64_t lo, std::uint64_t hi);
std::int64_t parse_int(const std::string &option, const std::string &text, std::int64_t lo, std::int64_t hi);
double parse_real(const std::string &option, const std::string &text, double lo, double hi, bool lo_open = false,
                  bool hi_open = false);

// The comma-separated items of a list option, empty items included (so that
// a caller can refuse "1,,2" or a trailing comma).
std::vector<std::string> split_list(const std::string &text);

// --- RAII handles ---------------------------------------------------------

struct ModelDeleter { void operator()(rover_model *p) const { rover_model_destroy(p); } };
struct PolicyDeleter { void operator()(rover_policy *p) const { rover_policy_destroy(p); } };
struct AbstractionDeleter { void operator()(rover_abstraction *p) const { rover_abstraction_destroy(p); } };
struct LearnerDeleter { void operator()(rover_learner *p) const { rover_learner_destroy(p); } };
struct SimDeleter { void operator()(rover_sim *p) const { rover_sim_destroy(p); } };

using Model = std::unique_ptr<rover_model, ModelDeleter>;
using Policy = std::unique_ptr<rover_policy, PolicyDeleter>;
using Abstraction = std::unique_ptr<rover_abstraction, AbstractionDeleter>;
using Learner = std::unique_ptr<rover_learner, LearnerDeleter>;
using Sim = std::unique_ptr<rover_sim, SimDeleter>;

// The built-in defaults when path is empty, otherwise the parameter file.
Model load_model(const std::string &path);

// A threshold policy (0..10).
Policy make_threshold_policy(int threshold);

// A policy or learner file; with allow_mismatch a file made for another
// model is accepted and the library's warning printed.
Policy load_policy_file(const rover_model *model, const std::string &path, bool allow_mismatch);

// "threshold:K" or a file path.
struct PolicySpec {
    std::string text;      // as given
    bool is_threshold = false;
    int threshold = 0;
    std::string path;
    std::string lookahead;  // lookahead:SET: "macro" or "primitive"
};
PolicySpec parse_policy_spec(const std::string &option, const std::string &text);
// lookahead:SET: the solver's lookahead policy of the action set, solved
// here at the library's default grid (lookahead_spec.cpp).
Policy make_lookahead_policy(const rover_model *model, const std::string &actions);
// Where only a file is taken: refuses "threshold:K" (when no file has that
// name) with a message that names the option that takes a threshold.
void refuse_policy_spec_as_file(const std::string &option, const std::string &text,
                                const std::string &threshold_option);
Policy make_policy(const rover_model *model, const PolicySpec &spec, bool allow_mismatch);

// Parameters used to describe a model in outputs.
double model_param(const rover_model *model, const char *name);
std::string model_fingerprint_hex(const rover_model *model);

// --- evaluation helpers ---------------------------------------------------

// With a meter (and progress shown), the episodes done are reported to it
// as they finish, counted from `base` (the work before this evaluation).
rover_summary evaluate(const rover_model *model, const rover_policy *policy, std::uint64_t episodes,
                       std::uint64_t seed, std::uint32_t threads, rover::util::progress::Meter *meter = nullptr,
                       double base = 0.0);

// rover_ttest_summary(), except that two samples without variance (a
// reward-free model: every episode returns the same value) give a result
// instead of an error: t undefined (NaN, null in JSON), df as usual
// (Welch: NaN), p = 1 when the means are equal and 0 when they differ (the
// difference is then exact), the interval [difference, difference]; and
// degenerate is set so that the output can say so.
rover_ttest_result ttest(const rover_summary &a, const rover_summary &b, int kind, double confidence,
                         bool &degenerate);
extern const char *const kDegenerateNote;

// The per-time-bin thresholds of a threshold or tabular policy.
std::vector<int> policy_thresholds(const rover_policy *policy);

// --- output ---------------------------------------------------------------

// Appends to standard output; flush_stdout() reports a failed write.
void out(const std::string &text);
void outf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
std::string strf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void flush_stdout();  // throws RuntimeError if standard output could not be written

// Joins integers with a separator.
std::string join(const std::vector<int> &v, const char *sep = " ");

// --- progress on standard error (progress.hpp: --progress, --quiet) --------

// A stage's line without a count ("solving the macro problem"), for work
// that reports no progress of its own; work that does uses a ProgressMeter.
void progress_line(const std::string &text);
// Clears the progress line.
void progress_done();

}  // namespace rover_cli
