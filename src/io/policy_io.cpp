#include "io/policy_io.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "util/json.hpp"
#include "io/solver_io.hpp"
#include "util/error.hpp"
#include "util/escape.hpp"

namespace rover::io {

namespace {

constexpr const char *kPolicyFormat = "rover-mdp/policy";
constexpr const char *kLearnerFormat = "rover-mdp/learner";
constexpr std::uint64_t kVersion = 1;

// Learner format version 2 (docs/formats.md, "Learner files, version 2"):
// the magic, a 32-bit little-endian header length, a JSON header, then Q and
// the visit counts as raw little-endian arrays whose checksum is in the header.
constexpr std::uint64_t kBinaryVersion = 2;
constexpr unsigned char kMagic[8] = {0x89, 'R', 'M', 'L', '\r', '\n', 0x1A, '\n'};
constexpr std::size_t kPrefixBytes = sizeof kMagic + 4;
constexpr std::size_t kMaxHeaderBytes = 65536;
// Learners up to this many abstract states keep the JSON format of version
// 1, which every 1.x library reads; even at the longest number texts such a
// file stays well under the 16 MiB limit of the JSON readers (about 134
// bytes per state at most: 8.8 MB).
constexpr std::size_t kJsonLearnerMaxStates = 65536;
constexpr const char *kChecksumName = "fnv1a64-words";
// Learners other than the paper's (another algorithm or the primitive
// actions) are written as versions 3 (JSON) and 4 (binary): versions 1 and 2
// plus "algorithm", "actions" and settings.lambda, with Q rows as wide as the
// action set. A reader of versions 1 and 2 only (release 1.2's) refuses them
// instead of taking them for first-visit Monte Carlo.
constexpr std::uint64_t kJsonAlgorithmsVersion = 3;
constexpr std::uint64_t kBinaryAlgorithmsVersion = 4;

bool paper_learner(const Learner &l) {
    return l.algorithm() == Algorithm::mc && l.action_set() == ActionSet::macro;
}

// What versions 3 and 4 add to the header, checked; versions 1 and 2 are the paper's learner.
struct LearnerKind {
    Algorithm algorithm = Algorithm::mc;
    ActionSet actions = ActionSet::macro;
};

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

ojson abstraction_json(const Abstraction &a) {
    ojson j;
    j["time_bins"] = a.time_bins;
    j["battery_bins"] = a.battery_bins;
    j["storage_bins"] = a.storage_bins;
    j["difficulty_bins"] = a.difficulty_bins;
    j["day_length"] = a.day_length;
    j["battery_capacity"] = a.battery_capacity;
    j["storage_capacity"] = a.storage_capacity;
    return j;
}

std::uint32_t get_bins(const json &j, const char *key, const std::string &origin) {
    std::uint64_t v = get_uint(j, key, origin);
    if (v < 1 || v > ROVER_MAX_BINS) {
        fail(ROVER_E_PARSE, origin + ": abstraction." + key + " = " + std::to_string(v) + " is outside [1, " +
                                std::to_string(ROVER_MAX_BINS) + "]");
    }
    return static_cast<std::uint32_t>(v);
}

// The abstraction a file names, rebuilt against the model and checked to fit it.
Abstraction read_abstraction(const json &doc, const Model &m, const std::string &origin) {
    const json &j = get_member(doc, "abstraction", json::value_t::object, origin);
    std::uint32_t tb = get_bins(j, "time_bins", origin), bb = get_bins(j, "battery_bins", origin),
                  sb = get_bins(j, "storage_bins", origin), db = get_bins(j, "difficulty_bins", origin);
    double day = get_number(j, "day_length", origin), cap = get_number(j, "battery_capacity", origin);
    double sto = get_number(j, "storage_capacity", origin);
    if (day != m.day_length || cap != m.battery_capacity || sto != m.storage_capacity) {
        fail(ROVER_E_MISMATCH, origin + ": the file's abstraction was made for day_length " + format_double(day) +
                                   ", battery_capacity " + format_double(cap) + ", storage_capacity " +
                                   format_double(sto) + ", but the model has " + format_double(m.day_length) + ", " +
                                   format_double(m.battery_capacity) + ", " + std::to_string(m.storage_capacity));
    }
    try {
        return Abstraction(m, tb, bb, sb, db);
    } catch (const Error &e) {
        fail(e.status() == ROVER_E_LIMIT ? ROVER_E_LIMIT : ROVER_E_PARSE, origin + ": abstraction: " + e.what());
    }
}

void check_header(const json &doc, const char *format, const std::string &origin) {
    if (!doc.is_object()) fail(ROVER_E_PARSE, origin + ": the document must be a JSON object");
    const json &f = get_member(doc, "format", json::value_t::string, origin);
    if (f.get<std::string>() != format) {
        fail(ROVER_E_PARSE, origin + ": field \"format\" is \"" + util::escape(f.get<std::string>()) + "\", expected \"" + format + "\"");
    }
    std::uint64_t v = get_uint(doc, "version", origin);
    if (v != kVersion) {
        fail(ROVER_E_PARSE, origin + ": format version " + std::to_string(v) + " is not supported (this library reads version " +
                                std::to_string(kVersion) + ")");
    }
}

std::uint64_t parse_fingerprint(const std::string &hex) {
    if (hex.size() != 16) return 0;
    std::uint64_t v = 0;
    for (char c : hex) {
        int d = (c >= '0' && c <= '9') ? c - '0' : (c >= 'a' && c <= 'f') ? c - 'a' + 10 : -1;
        if (d < 0) return 0;
        v = v << 4 | static_cast<std::uint64_t>(d);
    }
    return v;
}

void check_fingerprint(const json &doc, const Model &m, const std::string &origin, LoadOptions opt,
                       LoadReport &report) {
    const std::string fp = get_member(doc, "model_fingerprint", json::value_t::string, origin).get<std::string>();
    const std::string mine = fingerprint_hex(m.params.fingerprint());
    report.model_fingerprint = m.params.fingerprint();
    report.file_fingerprint = parse_fingerprint(fp);
    if (fp == mine) return;
    report.model_mismatch = true;
    std::string msg = origin + ": made for the model with fingerprint " + util::escape(fp) + ", but this model's is " + mine;
    if (!opt.allow_model_mismatch) fail(ROVER_E_MISMATCH, msg + " (allow it explicitly to load anyway)");
    report.warning = "warning: " + msg;
}

std::vector<std::uint8_t> read_choices(const json &doc, std::size_t states, const std::string &origin) {
    const json &c = get_member(doc, "choices", json::value_t::array, origin);
    if (c.size() != states) {
        fail(ROVER_E_PARSE, origin + ": \"choices\" has " + std::to_string(c.size()) + " entries; the abstraction has " +
                                std::to_string(states) + " states");
    }
    std::vector<std::uint8_t> out(states);
    for (std::size_t i = 0; i < states; ++i) {
        if (!c[i].is_number_unsigned() || c[i].get<std::uint64_t>() > 1) {
            fail(ROVER_E_PARSE, origin + ": choices[" + std::to_string(i) + "] must be 0 (leave) or 1 (investigate)");
        }
        out[i] = static_cast<std::uint8_t>(c[i].get<std::uint64_t>());
    }
    return out;
}

template <class T, class Get>
void read_pairs(const json &doc, const char *key, std::size_t states, unsigned width, const std::string &origin, T *out,
                Get get) {
    const json &arr = get_member(doc, key, json::value_t::array, origin);
    if (arr.size() != states) {
        fail(ROVER_E_PARSE, origin + ": \"" + key + "\" has " + std::to_string(arr.size()) + " rows; the abstraction has " +
                                std::to_string(states) + " states");
    }
    for (std::size_t s = 0; s < states; ++s) {
        const json &row = arr[s];
        if (!row.is_array() || row.size() != width) {
            fail(ROVER_E_PARSE, origin + ": " + key + "[" + std::to_string(s) + "] must be " +
                                    (width == 2 ? std::string("a pair [leave, investigate]")
                                                : "a row of " + std::to_string(width) + " values (one per action)"));
        }
        for (std::size_t a = 0; a < width; ++a) {
            out[width * s + a] = get(row[a], std::string(key) + "[" + std::to_string(s) + "][" + std::to_string(a) + "]");
        }
    }
}

std::string origin_of(const std::string &path) { return util::quote(path); }

// Never a file that the loader refuses (JSON would hold null for a NaN).
void check_finite_tables(const Learner &l) {
    const double *q = l.q.data();
    for (std::size_t i = 0; i < l.value_count(); ++i) {
        if (!std::isfinite(q[i])) {
            fail(ROVER_E_INVALID_ARGUMENT, "the learner's q[" + std::to_string(i / l.action_count()) + "][" +
                                               std::to_string(i % l.action_count()) + "] is not finite (" +
                                               format_double(q[i]) + "); nothing was written");
        }
    }
    for (std::size_t i = 0; i < l.high.size(); ++i) {
        if (!std::isfinite(l.high[i])) {
            fail(ROVER_E_INVALID_ARGUMENT, "the learner's high[" + std::to_string(i) + "] is not finite (" +
                                               format_double(l.high[i]) + "); nothing was written");
        }
    }
}

// --- version 2: binary payload ------------------------------------------------

constexpr bool kLittleEndian = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

// FNV-1a-64 (the standard offset basis and prime) over 64-bit little-endian
// words instead of bytes: 8 times fewer dependent multiplications, fast
// enough for 320 MB. It detects corruption and truncation; it is not a
// defence against forgery, which the reader does not need: every value is
// validated anyway.
struct WordHash {
    std::uint64_t h = 14695981039346656037ull;
    void add(std::uint64_t word) {
        h ^= word;
        h *= 1099511628211ull;
    }
};

std::uint64_t to_le(std::uint64_t w) { return kLittleEndian ? w : __builtin_bswap64(w); }

template <class T>
std::uint64_t word_of(T v) {
    static_assert(sizeof(T) == 8, "the payload holds 64-bit words");
    std::uint64_t w;
    std::memcpy(&w, &v, 8);
    return w;
}

// The "settings" object of a learner file (both versions), checked.
LearnerSettings read_settings(const json &doc, const std::string &origin, bool with_lambda) {
    const json &set = get_member(doc, "settings", json::value_t::object, origin);
    LearnerSettings st;
    st.alpha = get_number(set, "alpha", origin);
    st.epsilon = get_number(set, "epsilon", origin);
    st.initial_q = get_number(set, "initial_q", origin);
    if (with_lambda) {
        st.lambda = get_number(set, "lambda", origin);
        if (!(st.lambda >= 0.0 && st.lambda <= 1.0)) fail(ROVER_E_PARSE, origin + ": settings.lambda must lie in [0, 1]");
    }
    if (!(st.alpha > 0.0 && st.alpha <= 1.0)) fail(ROVER_E_PARSE, origin + ": settings.alpha must lie in (0, 1]");
    if (!(st.epsilon >= 0.0 && st.epsilon <= 1.0)) fail(ROVER_E_PARSE, origin + ": settings.epsilon must lie in [0, 1]");
    return st;
}

LearnerKind read_kind(const json &doc, const std::string &origin) {
    LearnerKind k;
    const std::string name = get_member(doc, "algorithm", json::value_t::string, origin).get<std::string>();
    const int a = algorithm_from_name(name.c_str());
    if (a < 0) fail(ROVER_E_PARSE, origin + ": \"algorithm\" = \"" + util::escape(name) + "\" is not a learner algorithm");
    k.algorithm = static_cast<Algorithm>(a);
    const std::string acts = get_member(doc, "actions", json::value_t::string, origin).get<std::string>();
    if (acts == "macro") k.actions = ActionSet::macro;
    else if (acts == "primitive") k.actions = ActionSet::primitive;
    else fail(ROVER_E_PARSE, origin + ": \"actions\" must be \"macro\" or \"primitive\", not \"" + util::escape(acts) + "\"");
    return k;
}

// A learner as a file describes it, its tables not yet read.
std::unique_ptr<Learner> make_learner(const ModelPtr &m, const Abstraction &a, std::uint64_t seed, LearnerKind k,
                                      const std::string &origin) {
    try {
        return std::make_unique<Learner>(m, a, seed, k.algorithm, k.actions);
    } catch (const Error &e) {
        fail(e.status() == ROVER_E_LIMIT ? ROVER_E_LIMIT : ROVER_E_PARSE, origin + ": " + e.what());
    }
}

bool has_magic(const std::string &path) {
    std::FILE *f = std::fopen(path.c_str(), "rb");
    if (!f) return false;  // the reader that follows reports the error
    unsigned char buf[sizeof kMagic];
    bool yes = std::fread(buf, 1, sizeof buf, f) == sizeof buf && std::memcmp(buf, kMagic, sizeof kMagic) == 0;
    std::fclose(f);
    return yes;
}

void put_u32(std::string &out, std::uint32_t v) {
    for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((v >> (8 * b)) & 0xFF));
}

ojson learner_header(const Learner &l, std::uint64_t version) {
    // Reserved so that it never grows (see file_object()).
    ojson doc = ojson::object();
    doc.get_ref<ojson::object_t &>().reserve(16);
    doc["format"] = kLearnerFormat;
    doc["version"] = version;
    doc["model_fingerprint"] = fingerprint_hex(l.model()->params.fingerprint());
    if (!paper_learner(l)) {
        doc["algorithm"] = algorithm_name(l.algorithm());
        doc["actions"] = l.action_set() == ActionSet::macro ? "macro" : "primitive";
    }
    doc["abstraction"] = abstraction_json(l.abstraction());
    doc["settings"] = {{"alpha", l.settings.alpha}, {"epsilon", l.settings.epsilon}, {"initial_q", l.settings.initial_q}};
    if (!paper_learner(l)) doc["settings"]["lambda"] = l.settings.lambda;
    doc["seed"] = l.seed();
    doc["episodes"] = l.episodes();
    return doc;
}

void save_learner_binary(const Learner &l, const std::string &path) {
    const std::size_t n = l.value_count();
    const std::size_t nh = l.high.size();
    const std::size_t payload = 16 * n + 16 * nh;
    WordHash hash;
    const double *q = l.q.data();
    const std::uint64_t *v = l.visits.data();
    for (std::size_t i = 0; i < n; ++i) hash.add(word_of(q[i]));
    for (std::size_t i = 0; i < n; ++i) hash.add(v[i]);
    for (std::size_t i = 0; i < nh; ++i) hash.add(word_of(l.high[i]));
    for (std::size_t i = 0; i < nh; ++i) hash.add(l.high_visits[i]);
    ojson doc = learner_header(l, paper_learner(l) ? kBinaryVersion : kBinaryAlgorithmsVersion);
    TeardownGuard<ojson> free_doc(doc);
    const std::string w = std::to_string(l.action_count());
    std::string layout = "q float64 [states][" + w + "], then visits uint64 [states][" + w + "]";
    if (nh) layout += ", then high float64 [resource states], then high_visits uint64 [resource states]";
    doc["payload"] = {{"layout", layout + ", little-endian"},
                      {"bytes", payload},
                      {"checksum", kChecksumName},
                      {"checksum_value", fingerprint_hex(hash.h)}};
    std::string header = doc.dump(1) + "\n";
    // Spaces (JSON whitespace) so that the payload starts on an 8-byte boundary.
    while ((kPrefixBytes + header.size()) % 8 != 0) header.push_back(' ');
    if (header.size() > kMaxHeaderBytes) fail(ROVER_E_INTERNAL, "learner header over its limit");
    std::string text;
    text.reserve(kPrefixBytes + header.size() + payload);
    text.append(reinterpret_cast<const char *>(kMagic), sizeof kMagic);
    put_u32(text, static_cast<std::uint32_t>(header.size()));
    text += header;
    const std::size_t at = text.size();
    text.resize(at + payload);
    char *out = &text[at];
    for (std::size_t i = 0; i < n; ++i, out += 8) {
        const std::uint64_t w = to_le(word_of(q[i]));
        std::memcpy(out, &w, 8);
    }
    for (std::size_t i = 0; i < n; ++i, out += 8) {
        const std::uint64_t w = to_le(v[i]);
        std::memcpy(out, &w, 8);
    }
    for (std::size_t i = 0; i < nh; ++i, out += 8) {
        const std::uint64_t w = to_le(word_of(l.high[i]));
        std::memcpy(out, &w, 8);
    }
    for (std::size_t i = 0; i < nh; ++i, out += 8) {
        const std::uint64_t w = to_le(l.high_visits[i]);
        std::memcpy(out, &w, 8);
    }
    // H has at most a tenth as many entries as the abstraction has states.
    write_atomic(path, text, kPrefixBytes + kMaxHeaderBytes + 32 * static_cast<std::size_t>(ROVER_MAX_ABSTRACT_STATES) +
                                 2 * static_cast<std::size_t>(ROVER_MAX_ABSTRACT_STATES));
}

struct File {
    std::FILE *f;
    ~File() {
        if (f) std::fclose(f);
    }
};

void read_exact(std::FILE *f, void *dst, std::size_t n, const std::string &origin) {
    if (std::fread(dst, 1, n, f) != n) {
        if (std::ferror(f)) fail(ROVER_E_IO, "cannot read " + origin + ": " + std::strerror(errno));
        fail(ROVER_E_PARSE, origin + ": the file ends early");
    }
}

// Reads and validates everything the header declares before allocating the
// learner: the abstraction (bounded by ROVER_MAX_ABSTRACT_STATES), the
// settings, the model fingerprint, and that the file's size is exactly what
// the header declares. Only then are the tables allocated and read, and the
// checksum and every Q value checked.
std::unique_ptr<Learner> load_learner_binary(const ModelPtr &m, const std::string &path, LoadOptions opt,
                                               LoadReport &report) {
    const std::string origin = origin_of(path);
    File file{std::fopen(path.c_str(), "rb")};
    if (!file.f) fail(ROVER_E_IO, "cannot open " + origin + ": " + std::strerror(errno));
    struct stat st {};
    if (::fstat(::fileno(file.f), &st) != 0) fail(ROVER_E_IO, "cannot stat " + origin + ": " + std::strerror(errno));
    const auto size = static_cast<std::uint64_t>(st.st_size);
    unsigned char prefix[kPrefixBytes];
    read_exact(file.f, prefix, sizeof prefix, origin);
    if (std::memcmp(prefix, kMagic, sizeof kMagic) != 0) fail(ROVER_E_PARSE, origin + ": not a binary learner file");
    std::uint32_t hlen = 0;
    for (int b = 0; b < 4; ++b) hlen |= static_cast<std::uint32_t>(prefix[sizeof kMagic + b]) << (8 * b);
    if (hlen < 2 || hlen > kMaxHeaderBytes) {
        fail(ROVER_E_PARSE, origin + ": header length " + std::to_string(hlen) + " is outside [2, " +
                                std::to_string(kMaxHeaderBytes) + "]");
    }
    std::string header(hlen, '\0');
    read_exact(file.f, header.data(), hlen, origin);
    Document parsed = parse(header, origin + " (header)");
    const json &doc = parsed.root();
    if (!doc.is_object()) fail(ROVER_E_PARSE, origin + ": the header must be a JSON object");
    const json &f = get_member(doc, "format", json::value_t::string, origin);
    if (f.get<std::string>() != kLearnerFormat) {
        fail(ROVER_E_PARSE, origin + ": field \"format\" is \"" + f.get<std::string>() + "\", expected \"" +
                                kLearnerFormat + "\"");
    }
    const std::uint64_t version = get_uint(doc, "version", origin);
    if (version != kBinaryVersion && version != kBinaryAlgorithmsVersion) {
        fail(ROVER_E_PARSE, origin + ": binary learner format version " + std::to_string(version) +
                                " is not supported (this library reads versions " + std::to_string(kBinaryVersion) +
                                " and " + std::to_string(kBinaryAlgorithmsVersion) + ")");
    }
    const bool kinds = version == kBinaryAlgorithmsVersion;
    const LearnerKind kind = kinds ? read_kind(doc, origin) : LearnerKind{};
    Abstraction a = read_abstraction(doc, *m, origin);
    const LearnerSettings ls = read_settings(doc, origin, kinds);
    const std::uint64_t seed = get_uint(doc, "seed", origin);
    const std::uint64_t episodes = get_uint(doc, "episodes", origin);
    const json &pl = get_member(doc, "payload", json::value_t::object, origin);
    const std::uint64_t bytes = get_uint(pl, "bytes", origin);
    const std::uint64_t rows = kind.actions == ActionSet::macro ? a.states : 6 * static_cast<std::uint64_t>(a.states);
    const unsigned width = kind.actions == ActionSet::macro ? 2 : 4;
    // The hierarchical learner's H and its visit counts follow (docs/formats.md).
    const std::uint64_t high_rows = kind.algorithm == Algorithm::hierarchical ? a.states / (10 * a.difficulty_bins) : 0;
    const std::uint64_t expected = 16 * width * rows + 16 * high_rows;
    if (rows * width > 2 * static_cast<std::uint64_t>(ROVER_MAX_ABSTRACT_STATES)) {
        fail(ROVER_E_LIMIT, origin + ": " + std::to_string(rows * width) + " Q values are over the limit of " +
                                std::to_string(2ull * ROVER_MAX_ABSTRACT_STATES));
    }
    if (bytes != expected) {
        fail(ROVER_E_PARSE, origin + ": payload.bytes = " + std::to_string(bytes) + ", but " +
                                std::to_string(rows) + " states take " + std::to_string(expected));
    }
    if (get_member(pl, "checksum", json::value_t::string, origin).get<std::string>() != kChecksumName) {
        fail(ROVER_E_PARSE, origin + ": payload.checksum must be \"" + kChecksumName + "\"");
    }
    const std::string sum = get_member(pl, "checksum_value", json::value_t::string, origin).get<std::string>();
    if (size != kPrefixBytes + hlen + expected) {
        fail(ROVER_E_PARSE, origin + ": the file has " + std::to_string(size) + " bytes; its header declares " +
                                std::to_string(kPrefixBytes + hlen + expected));
    }
    check_fingerprint(doc, *m, origin, opt, report);

    auto l = make_learner(m, a, seed, kind, origin);
    const std::size_t n = l->value_count();
    double *q = l->q.data();
    std::uint64_t *v = l->visits.data();
    read_exact(file.f, q, 8 * n, origin);
    read_exact(file.f, v, 8 * n, origin);
    const std::size_t nh = l->high.size();
    read_exact(file.f, l->high.data(), 8 * nh, origin);
    read_exact(file.f, l->high_visits.data(), 8 * nh, origin);
    WordHash hash;
    for (std::size_t i = 0; i < n; ++i) {
        std::uint64_t w = to_le(word_of(q[i]));
        std::memcpy(&q[i], &w, 8);
        hash.add(w);
    }
    for (std::size_t i = 0; i < n; ++i) {
        v[i] = to_le(v[i]);
        hash.add(v[i]);
    }
    for (std::size_t i = 0; i < nh; ++i) {
        std::uint64_t w = to_le(word_of(l->high[i]));
        std::memcpy(&l->high[i], &w, 8);
        hash.add(w);
    }
    for (std::size_t i = 0; i < nh; ++i) {
        l->high_visits[i] = to_le(l->high_visits[i]);
        hash.add(l->high_visits[i]);
    }
    if (fingerprint_hex(hash.h) != sum) {
        fail(ROVER_E_PARSE, origin + ": the payload's checksum is " + fingerprint_hex(hash.h) + ", the header says " + sum +
                                " (a damaged file)");
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(q[i])) {
            fail(ROVER_E_PARSE, origin + ": q[" + std::to_string(i / width) + "][" + std::to_string(i % width) +
                                    "] must be a finite number");
        }
    }
    for (std::size_t i = 0; i < nh; ++i) {
        if (!std::isfinite(l->high[i])) fail(ROVER_E_PARSE, origin + ": high[" + std::to_string(i) + "] must be a finite number");
    }
    l->settings = ls;
    l->set_episodes(episodes);
    return l;
}

}  // namespace

std::string fingerprint_hex(std::uint64_t fp) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016" PRIx64, fp);
    return buf;
}

namespace {

// An ordered_json object is a std::vector of (const key, value) pairs: when
// it grows it copies its members (the pair's move may throw), a deep copy
// of a table already inserted. Reserved once, it never grows.
ojson file_object() {
    ojson doc = ojson::object();
    doc.get_ref<ojson::object_t &>().reserve(16);
    return doc;
}

}  // namespace

void save_policy(const Policy &p, const Model &m, const std::string &path) {
    ojson doc = file_object();
    TeardownGuard<ojson> free_doc(doc);
    doc["format"] = kPolicyFormat;
    doc["version"] = kVersion;
    doc["model_fingerprint"] = fingerprint_hex(m.params.fingerprint());
    if (auto *t = std::get_if<ThresholdPolicy>(&p)) {
        doc["kind"] = "threshold";
        doc["threshold"] = t->threshold;
    } else if (auto *tab = std::get_if<TabularPolicy>(&p)) {
        if (!tab->abstraction.fits(m)) fail(ROVER_E_MISMATCH, "the policy's abstraction does not fit the model");
        doc["kind"] = "tabular";
        doc["abstraction"] = abstraction_json(tab->abstraction);
        doc["choices"] = tab->table;
    } else if (auto *pt = std::get_if<PrimitiveTabularPolicy>(&p)) {
        if (!pt->abstraction.fits(m)) fail(ROVER_E_MISMATCH, "the policy's abstraction does not fit the model");
        doc["kind"] = "tabular-primitive";
        doc["abstraction"] = abstraction_json(pt->abstraction);
        doc["actions"] = pt->table;
    } else if (auto *sp = std::get_if<SolverPolicy>(&p)) {
        if (sp->lookahead) {
            fail(ROVER_E_INVALID_ARGUMENT,
                 "a lookahead policy cannot be saved: it decides from a value table of " +
                     std::to_string(sp->lookahead->table->bytes() / 1000000) +
                     " MB at the exact state; save the solver's stored-choice policy (rover_solver_policy, solve --out) "
                     "or solve again");
        }
        save_solution(*sp->solution, m, path);
        return;
    } else {
        fail(ROVER_E_INVALID_ARGUMENT, "a callback policy cannot be saved: it is code, not data");
    }
    write_atomic(path, doc.dump(1) + "\n");
}

Policy load_policy(const Model &m, const std::string &path, LoadOptions opt, LoadReport &report) {
    const std::string origin = origin_of(path);
    if (is_solution_file(path)) return SolverPolicy{load_solution(m, path, opt, report)};
    if (has_magic(path)) {
        auto l = load_learner_binary(std::make_shared<const Model>(m), path, opt, report);
        return l->greedy();
    }
    Document parsed = parse(read_file(path), origin);
    const json &doc = parsed.root();
    if (doc.is_object() && doc.contains("format") && doc["format"] == kLearnerFormat) {
        // A learner file serves as its greedy policy. Its tree is freed
        // first: load_learner() parses the file again.
        parsed.clear();
        auto l = load_learner(std::make_shared<const Model>(m), path, opt, report);
        return l->greedy();
    }
    check_header(doc, kPolicyFormat, origin);
    const std::string kind = get_member(doc, "kind", json::value_t::string, origin).get<std::string>();
    if (kind == "threshold") {
        std::uint64_t k = get_uint(doc, "threshold", origin);
        if (k > 10) fail(ROVER_E_PARSE, origin + ": \"threshold\" = " + std::to_string(k) + " is outside [0, 10]");
        check_fingerprint(doc, m, origin, opt, report);
        return ThresholdPolicy{static_cast<int>(k)};
    }
    if (kind == "tabular-primitive") {
        Abstraction a = read_abstraction(doc, m, origin);
        const json &c = get_member(doc, "actions", json::value_t::array, origin);
        if (c.size() != a.states * 6) {
            fail(ROVER_E_PARSE, origin + ": \"actions\" has " + std::to_string(c.size()) + " entries; the abstraction has " +
                                    std::to_string(a.states) + " states times 6 (pictures, spectrometer)");
        }
        std::vector<std::uint8_t> table(c.size());
        for (std::size_t i = 0; i < c.size(); ++i) {
            if (!c[i].is_number_unsigned() || c[i].get<std::uint64_t>() > 3) {
                fail(ROVER_E_PARSE, origin + ": actions[" + std::to_string(i) + "] must be a rover_action (0..3)");
            }
            table[i] = static_cast<std::uint8_t>(c[i].get<std::uint64_t>());
        }
        check_fingerprint(doc, m, origin, opt, report);
        return PrimitiveTabularPolicy{a, std::move(table)};
    }
    if (kind != "tabular") fail(ROVER_E_PARSE, origin + ": \"kind\" must be \"threshold\", \"tabular\" or \"tabular-primitive\", not \"" + util::escape(kind) + "\"");
    Abstraction a = read_abstraction(doc, m, origin);
    std::vector<std::uint8_t> table = read_choices(doc, a.states, origin);
    check_fingerprint(doc, m, origin, opt, report);
    return TabularPolicy{a, std::move(table)};
}

void save_learner(const Learner &l, const std::string &path) {
    check_finite_tables(l);
    // The same bound in values as for the paper's learner.
    if (l.value_count() > 2 * kJsonLearnerMaxStates) {
        save_learner_binary(l, path);
        return;
    }
    ojson doc = learner_header(l, paper_learner(l) ? kVersion : kJsonAlgorithmsVersion);
    TeardownGuard<ojson> free_doc(doc);
    ojson q = ojson::array(), visits = ojson::array();
    TeardownGuard<ojson> free_q(q), free_visits(visits);
    for (Eigen::Index s = 0; s < l.q.rows(); ++s) {
        if (l.action_count() == 2) {
            q.push_back({l.q(s, 0), l.q(s, 1)});
            visits.push_back({l.visits(s, 0), l.visits(s, 1)});
        } else {
            q.push_back({l.q(s, 0), l.q(s, 1), l.q(s, 2), l.q(s, 3)});
            visits.push_back({l.visits(s, 0), l.visits(s, 1), l.visits(s, 2), l.visits(s, 3)});
        }
    }
    doc["q"] = std::move(q);
    doc["visits"] = std::move(visits);
    if (l.algorithm() == Algorithm::hierarchical) {
        doc["high"] = l.high;
        doc["high_visits"] = l.high_visits;
    }
    // The greedy table: choices (macro) or greedy_actions (primitive).
    doc[l.action_set() == ActionSet::macro ? "choices" : "greedy_actions"] = l.greedy_choices();
    write_atomic(path, doc.dump(1) + "\n");
}

std::unique_ptr<Learner> load_learner(const ModelPtr &m, const std::string &path, LoadOptions opt,
                                      LoadReport &report) {
    const std::string origin = origin_of(path);
    if (has_magic(path)) return load_learner_binary(m, path, opt, report);
    Document parsed = parse(read_file(path), origin);
    const json &doc = parsed.root();
    bool kinds = false;
    if (doc.is_object() && doc.contains("version") && doc["version"] == kJsonAlgorithmsVersion) {
        // Version 3: the header of version 1 plus the learner's kind.
        if (get_member(doc, "format", json::value_t::string, origin).get<std::string>() != kLearnerFormat) {
            fail(ROVER_E_PARSE, origin + ": field \"format\" is not \"" + kLearnerFormat + "\"");
        }
        kinds = true;
    } else {
        check_header(doc, kLearnerFormat, origin);
    }
    const LearnerKind kind = kinds ? read_kind(doc, origin) : LearnerKind{};
    Abstraction a = read_abstraction(doc, *m, origin);
    const LearnerSettings st = read_settings(doc, origin, kinds);
    std::uint64_t seed = get_uint(doc, "seed", origin);
    std::uint64_t episodes = get_uint(doc, "episodes", origin);
    const std::size_t rows = kind.actions == ActionSet::macro ? a.states : a.states * 6;
    const unsigned width = kind.actions == ActionSet::macro ? 2 : 4;
    if (rows * width > 2 * kJsonLearnerMaxStates) {
        fail(ROVER_E_LIMIT, origin + ": " + std::to_string(rows * width) + " Q values are over the limit of a JSON learner file (" +
                                std::to_string(2 * kJsonLearnerMaxStates) + "; larger learners are written in binary)");
    }
    std::vector<double> q(rows * width);
    std::vector<std::uint64_t> visits(rows * width);
    read_pairs(doc, "q", rows, width, origin, q.data(), [&](const json &v, const std::string &where) {
        if (!v.is_number() || !std::isfinite(v.get<double>())) fail(ROVER_E_PARSE, origin + ": " + where + " must be a finite number");
        return v.get<double>();
    });
    read_pairs(doc, "visits", rows, width, origin, visits.data(), [&](const json &v, const std::string &where) {
        if (!v.is_number_unsigned()) fail(ROVER_E_PARSE, origin + ": " + where + " must be a non-negative integer");
        return v.get<std::uint64_t>();
    });
    std::vector<double> high;
    std::vector<std::uint64_t> high_visits;
    if (kind.algorithm == Algorithm::hierarchical) {
        // H over the resource states: (time, battery, storage) bins.
        const std::size_t nh = a.states / (10 * a.difficulty_bins);
        high.resize(nh);
        high_visits.resize(nh);
        const json &h = get_member(doc, "high", json::value_t::array, origin);
        const json &hv = get_member(doc, "high_visits", json::value_t::array, origin);
        if (h.size() != nh || hv.size() != nh) {
            fail(ROVER_E_PARSE, origin + ": \"high\" and \"high_visits\" must have " + std::to_string(nh) +
                                    " entries (the abstraction's resource states), not " + std::to_string(h.size()) +
                                    " and " + std::to_string(hv.size()));
        }
        for (std::size_t i = 0; i < nh; ++i) {
            if (!h[i].is_number() || !std::isfinite(h[i].get<double>())) {
                fail(ROVER_E_PARSE, origin + ": high[" + std::to_string(i) + "] must be a finite number");
            }
            if (!hv[i].is_number_unsigned()) {
                fail(ROVER_E_PARSE, origin + ": high_visits[" + std::to_string(i) + "] must be a non-negative integer");
            }
            high[i] = h[i].get<double>();
            high_visits[i] = hv[i].get<std::uint64_t>();
        }
    }
    check_fingerprint(doc, *m, origin, opt, report);
    auto l = make_learner(m, a, seed, kind, origin);
    l->settings = st;
    for (std::size_t i = 0; i < q.size(); ++i) {
        l->q.data()[i] = q[i];
        l->visits.data()[i] = visits[i];
    }
    if (!high.empty()) {
        l->high = std::move(high);
        l->high_visits = std::move(high_visits);
    }
    l->set_episodes(episodes);
    // "choices" is written for readers of the file (the greedy policy of q);
    // a file whose choices disagree with its q was edited or damaged.
    if (kind.actions == ActionSet::macro && doc.contains("choices")) {
        std::vector<std::uint8_t> choices = read_choices(doc, a.states, origin);
        std::vector<std::uint8_t> greedy = l->greedy_choices();
        for (std::size_t s = 0; s < a.states; ++s) {
            if (choices[s] != greedy[s]) {
                fail(ROVER_E_PARSE, origin + ": choices[" + std::to_string(s) + "] = " + std::to_string(choices[s]) +
                                        " disagrees with q, whose greedy choice is " + std::to_string(greedy[s]));
            }
        }
    }
    if (kind.actions == ActionSet::primitive && doc.contains("greedy_actions")) {
        const json &c = get_member(doc, "greedy_actions", json::value_t::array, origin);
        std::vector<std::uint8_t> greedy = l->greedy_choices();
        if (c.size() != greedy.size()) fail(ROVER_E_PARSE, origin + ": \"greedy_actions\" has " + std::to_string(c.size()) + " entries, q has " + std::to_string(greedy.size()) + " rows");
        for (std::size_t s = 0; s < greedy.size(); ++s) {
            if (!c[s].is_number_unsigned() || c[s].get<std::uint64_t>() != greedy[s]) {
                fail(ROVER_E_PARSE, origin + ": greedy_actions[" + std::to_string(s) + "] disagrees with q, whose greedy action is " +
                                        std::to_string(greedy[s]));
            }
        }
    }
    return l;
}

}  // namespace rover::io
