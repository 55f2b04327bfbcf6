// JSON form of a parameter set: {"format": "rover-mdp/params", "version": 1, <name>: <number>, ...}.
#include <nlohmann/json.hpp>

#include "util/json.hpp"
#include "util/error.hpp"
#include "model/params.hpp"
#include "util/escape.hpp"

namespace rover {

namespace {
constexpr const char *kFormat = "rover-mdp/params";
}

Params params_from_json(std::string_view text, const std::string &origin) {
    io::Document parsed = io::parse(text, origin);
    const nlohmann::json &doc = parsed.root();
    if (!doc.is_object()) fail(ROVER_E_PARSE, origin + ": the document must be a JSON object of parameters");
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
