#include "util/json.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <vector>

#include "util/error.hpp"
#include "util/escape.hpp"
#include "util/save_path.hpp"

namespace rover::io {

std::string read_file(const std::string &path) {
    std::FILE *f = std::fopen(path.c_str(), "rb");
    if (!f) fail(ROVER_E_IO, "cannot open " + util::quote(path) + ": " + std::strerror(errno));
    std::string text;
    char buf[65536];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
        if (text.size() + n > kMaxFileBytes) {
            std::fclose(f);
            fail(ROVER_E_LIMIT, util::quote(path) + " is larger than the limit of " + std::to_string(kMaxFileBytes) + " bytes");
        }
        text.append(buf, n);
    }
    bool bad = std::ferror(f) != 0;
    int err = errno;
    std::fclose(f);
    if (bad) fail(ROVER_E_IO, "cannot read " + util::quote(path) + ": " + std::strerror(err));
    return text;
}

Document parse(std::string_view text, const std::string &origin) {
    try {
        return util::read_json<nlohmann::json>(text, origin, kMaxFileBytes);
    } catch (const util::JsonError &e) {
        fail(e.problem == util::JsonProblem::too_large ? ROVER_E_LIMIT : ROVER_E_PARSE, e.what());
    }
}

void write_atomic(const std::string &path, const std::string &text, std::size_t max_bytes) {
    // Never write a file that its reader would refuse (a tabular policy of a
    // few million abstract states exceeds the JSON limit); the old file stays.
    if (text.size() > max_bytes) {
        if (util::PathCheck c = util::SaveTarget().open(path); !c) {
            fail(c.problem == util::PathProblem::invalid ? ROVER_E_INVALID_ARGUMENT : ROVER_E_IO, c.message);
        }
        fail(ROVER_E_LIMIT, util::quote(path) + " would have " + std::to_string(text.size()) +
                                " bytes, over the limit of " + std::to_string(max_bytes) +
                                " bytes that the loaders accept; nothing was written");
    }
    util::AtomicFile f;
    util::PathCheck c = f.open(path);
    if (c) {
        f.write(text);
        c = f.commit();
    }
    if (!c) fail(c.problem == util::PathProblem::invalid ? ROVER_E_INVALID_ARGUMENT : ROVER_E_IO, c.message);
}

const nlohmann::json &get_member(const nlohmann::json &obj, const char *key, nlohmann::json::value_t type,
                                 const std::string &origin) {
    auto it = obj.find(key);
    if (it == obj.end()) fail(ROVER_E_PARSE, origin + ": missing field \"" + key + "\"");
    bool ok = it->type() == type ||
              (type == nlohmann::json::value_t::number_float && it->is_number()) ||
              (type == nlohmann::json::value_t::number_unsigned && it->is_number_unsigned());
    if (!ok) fail(ROVER_E_PARSE, origin + ": field \"" + key + "\" has the wrong type (" + it->type_name() + ")");
    return *it;
}

double get_number(const nlohmann::json &obj, const char *key, const std::string &origin) {
    double v = get_member(obj, key, nlohmann::json::value_t::number_float, origin).get<double>();
    if (!std::isfinite(v)) fail(ROVER_E_PARSE, origin + ": field \"" + key + "\" is not finite");
    return v;
}

std::uint64_t get_uint(const nlohmann::json &obj, const char *key, const std::string &origin) {
    return get_member(obj, key, nlohmann::json::value_t::number_unsigned, origin).get<std::uint64_t>();
}

}  // namespace rover::io
