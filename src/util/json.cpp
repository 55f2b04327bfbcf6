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

namespace {

// A scan that skips strings: the DOM parser has no depth limit of its own.
void check_depth(std::string_view text, const std::string &origin) {
    int depth = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        char c = text[i];
        if (in_string) {
            if (c == '\\') ++i;
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > kMaxJsonDepth) {
                fail(ROVER_E_PARSE, origin + ": nesting deeper than " + std::to_string(kMaxJsonDepth) +
                                        " levels at byte " + std::to_string(i + 1));
            }
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
}

}  // namespace

Document::~Document() { teardown(root_); }

namespace {

// Builds the tree from nlohmann's SAX events, so that the root is ours to
// take apart when the parse fails (out of memory included), and refuses
// what no rover-mdp file contains before it costs memory.
class Builder {
public:
    using json = nlohmann::json;
    Builder(json &root, const std::string &origin) : root_(root), origin_(origin) {}

    bool null() { return put(json(nullptr)); }
    bool boolean(bool v) { return put(json(v)); }
    bool number_integer(json::number_integer_t v) { return put(json(v)); }
    bool number_unsigned(json::number_unsigned_t v) { return put(json(v)); }
    bool number_float(json::number_float_t v, const json::string_t &) { return put(json(v)); }
    bool string(json::string_t &v) { return put(json(std::move(v))); }
    bool binary(json::binary_t &) { return put(json(nullptr)); }  // not produced by the JSON reader
    bool start_object(std::size_t) { return open(json::value_t::object); }
    bool start_array(std::size_t) { return open(json::value_t::array); }
    bool end_object() { return close(); }
    bool end_array() { return close(); }
    bool key(json::string_t &k) {
        auto &obj = stack_.back()->get_ref<json::object_t &>();
        if (++members_ > kMaxJsonMembers) {
            fail(ROVER_E_PARSE, origin_ + ": more than " + std::to_string(kMaxJsonMembers) +
                                    " object members in all; no rover-mdp file has that many");
        }
        auto [it, inserted] = obj.emplace(k, json());
        if (!inserted) {
            fail(ROVER_E_PARSE, origin_ + ": duplicate key \"" + util::escape(k) +
                                    "\" in one object (each key may appear once)");
        }
        slot_ = &it->second;
        return true;
    }
    bool parse_error(std::size_t, const std::string &, const nlohmann::detail::exception &e) {
        // parse_error, and out_of_range for a number that overflows a double
        // ("1e400"): both are a bad document, not a library bug.
        // e.what() carries nlohmann's id prefix; keep its position and reason.
        std::string what = e.what();
        auto pos = what.find("] ");
        fail(ROVER_E_PARSE, origin_ + ": invalid JSON: " +
                                util::sanitize(pos == std::string::npos ? what : what.substr(pos + 2)));
    }

private:
    json *place(json &&v) {
        if (stack_.empty()) {
            root_ = std::move(v);
            return &root_;
        }
        json &top = *stack_.back();
        if (top.is_array()) return &top.get_ref<json::array_t &>().emplace_back(std::move(v));
        *slot_ = std::move(v);
        return slot_;
    }
    bool put(json &&v) {
        ++values_;
        place(std::move(v));
        return true;
    }
    bool open(json::value_t t) {
        // A container costs tens of bytes, a scalar 16: a tree of mostly
        // empty or one-element containers is the expensive kind.
        if (++containers_ > kMaxJsonContainers + values_ / 2 + stack_.size()) {
            fail(ROVER_E_PARSE, origin_ + ": more arrays and objects than values (" + std::to_string(containers_) +
                                    " containers for " + std::to_string(values_) +
                                    " values so far); no rover-mdp file is shaped like that");
        }
        stack_.push_back(place(json(t)));
        return true;
    }
    bool close() {
        stack_.pop_back();
        return true;
    }

    json &root_;
    const std::string &origin_;
    std::vector<json *> stack_;
    json *slot_ = nullptr;
    std::size_t members_ = 0, containers_ = 0, values_ = 0;
};

}  // namespace

Document parse(std::string_view text, const std::string &origin) {
    if (text.size() > kMaxFileBytes) {
        fail(ROVER_E_LIMIT, origin + ": document larger than the limit of " + std::to_string(kMaxFileBytes) + " bytes");
    }
    check_depth(text, origin);
    Document doc;
    Builder b(doc.root(), origin);
    // Exceptions (ours, bad_alloc) leave through sax_parse; doc's destructor
    // frees the partial tree without allocating.
    nlohmann::json::sax_parse(text.begin(), text.end(), &b);
    return doc;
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
