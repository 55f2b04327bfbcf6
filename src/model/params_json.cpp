// JSON form of a parameter set: {"format": "rover-mdp/params", "version": 1, <name>: <number>, ...}.
#include <algorithm>

#include <nlohmann/json.hpp>

#include "util/json.hpp"
#include "util/error.hpp"
#include "model/params.hpp"
#include "util/escape.hpp"

namespace rover {

namespace {
constexpr const char *kFormat = "rover-mdp/params";

// The other files of the project (docs/formats.md), named when one is given
// where a parameter file is expected, so that the message says what the
// file is rather than which of its fields is not a parameter.
const char *other_kind(const std::string &format) {
    if (format == "rover-mdp/policy") return "a policy file";
    if (format == "rover-mdp/learner") return "a learner file";
    if (format == "rover-mdp/solver-policy") return "a solver-policy file";
    if (format == "rover-mdp/sweep") return "a sweep file";
    return nullptr;
}

[[noreturn]] void fail_kind(const std::string &origin, const char *kind, const std::string &format) {
    fail(ROVER_E_PARSE, origin + " is " + kind + " (format \"" + format + "\"), not a parameter file (format \"" +
                            kFormat + "\"); a policy or learner file goes where a policy is expected (--policy)");
}

// A binary learner file or a solver-policy file starts with bytes that are
// not JSON; their header names the format.
void check_not_binary(std::string_view text, const std::string &origin) {
    if (text.size() >= 4 && static_cast<unsigned char>(text[0]) == 0x89 && text.substr(1, 3) == "RML") {
        fail_kind(origin, "a learner file", "rover-mdp/learner");
    }
    const std::string_view first = text.substr(0, std::min<std::size_t>(text.find('\n'), 4096));
    if (first.find("\"rover-mdp/solver-policy\"") != std::string_view::npos && text.find('\0') != std::string_view::npos) {
        fail_kind(origin, "a solver-policy file", "rover-mdp/solver-policy");
    }
}
}  // namespace

Params params_from_json(std::string_view text, const std::string &origin) {
    check_not_binary(text, origin);
    io::Document parsed = io::parse(text, origin);
    const nlohmann::json &doc = parsed.root();
    if (!doc.is_object()) fail(ROVER_E_PARSE, origin + ": the document must be a JSON object of parameters");
    // The format first: another file's fields are not worth naming.
    if (doc.contains("format") && doc["format"].is_string()) {
        const std::string format = doc["format"].get<std::string>();
        if (const char *kind = other_kind(format)) fail_kind(origin, kind, format);
    }
    std::array<double, kParamCount> v = Params().values();
    for (auto it = doc.begin(); it != doc.end(); ++it) {
        const std::string &key = it.key();
        if (key == "format") {
            if (!it->is_string() || it->get<std::string>() != kFormat) {
                fail(ROVER_E_PARSE, origin + ": field \"format\" must be \"" + kFormat + "\"");
            }
            continue;
        }
        if (key == "version") {
            if (!it->is_number_unsigned() || it->get<std::uint64_t>() != 1) {
                fail(ROVER_E_PARSE, origin + ": field \"version\" must be 1 (this library reads version 1)");
            }
            continue;
        }
        std::size_t i = param_index(key);
        if (i == kParamCount) fail(ROVER_E_PARSE, origin + ": unknown parameter \"" + util::escape(key) + "\"");
        if (!it->is_number()) {
            fail(ROVER_E_PARSE, origin + ": parameter \"" + util::escape(key) + "\" must be a number, not " + it->type_name());
        }
        v[i] = it->get<double>();
    }
    try {
        return Params::from_values(v);
    } catch (const Error &e) {
        fail(e.status(), origin + ": " + e.what());
    }
}

Params params_from_file(const std::string &path) {
    return params_from_json(io::read_file(path), util::quote(path));
}

std::string params_to_json(const Params &p) {
    // nlohmann::ordered_json keeps the table order, which makes files diff well.
    nlohmann::ordered_json doc;
    doc["format"] = kFormat;
    doc["version"] = 1;
    const auto &t = param_table();
    for (std::size_t i = 0; i < kParamCount; ++i) {
        // As in the fingerprint: a parameter added after release 1.1 is
        // written only when it is not at its default, so that a default
        // model's file stays the one 1.1 wrote (and 1.1 can read it).
        if (i >= kFingerprintCore && p.get(i) == t[i].default_value) continue;
        if (t[i].integer) doc[t[i].name] = static_cast<std::int64_t>(p.get(i));
        else doc[t[i].name] = p.get(i);
    }
    return doc.dump(2) + "\n";
}

}  // namespace rover
