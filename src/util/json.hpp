// Reading, parsing and atomically writing the library's JSON files.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "util/error.hpp"
#include "util/json_reader.hpp"

namespace rover {
// Limit on parameter and policy files, protecting memory.
inline constexpr std::size_t kMaxFileBytes = util::kMaxJsonBytes;
}  // namespace rover

namespace rover::io {

// Whole file, refusing files over kMaxFileBytes; throws Error(ROVER_E_IO / ROVER_E_LIMIT).
std::string read_file(const std::string &path);

// The tree helpers of the one JSON reader (util/json_reader.hpp).
template <class Json>
void teardown(Json &j) noexcept {
    util::json_teardown(j);
}

// Takes a tree the code builds (a file being saved) apart when it goes out
// of scope, so that an exception (bad_alloc) never reaches nlohmann's
// allocating destructor with a large tree.
template <class Json>
class TeardownGuard {
public:
    explicit TeardownGuard(Json &j) : j_(j) {}
    TeardownGuard(const TeardownGuard &) = delete;
    TeardownGuard &operator=(const TeardownGuard &) = delete;
    ~TeardownGuard() { teardown(j_); }

private:
    Json &j_;
};

// A parsed document that frees itself without allocating.
using Document = util::JsonDocument<nlohmann::json>;

// util::read_json() with the position of the first problem in the message
// (the limits are listed in util/json_reader.hpp); its errors become
// Error(ROVER_E_LIMIT) for a document over kMaxFileBytes, else
// Error(ROVER_E_PARSE).
Document parse(std::string_view text, const std::string &origin);

// Write to a new ".rover-tmp.<pid>.<n>.<name>" in the destination's
// directory (util/save_path.hpp: created with O_EXCL | O_NOFOLLOW, unique per
// call, its name within NAME_MAX), flush and fsync, then rename over path,
// so that an interrupted or failed save never replaces a good file. A
// destination that exists and is not a regular file (or a symlink to one)
// is refused with ROVER_E_IO, an empty path with ROVER_E_INVALID_ARGUMENT.
// max_bytes: the largest file its reader accepts (the JSON readers' limit
// unless a format says otherwise); a larger text is refused, nothing written.
void write_atomic(const std::string &path, const std::string &text, std::size_t max_bytes = kMaxFileBytes);

inline constexpr int kMaxJsonDepth = util::kMaxJsonDepth;
inline constexpr std::size_t kMaxJsonMembers = util::kMaxJsonMembers;
inline constexpr std::size_t kMaxJsonContainers = util::kMaxJsonContainers;

// Accessors that name the field in their errors.
double get_number(const nlohmann::json &obj, const char *key, const std::string &origin);
std::uint64_t get_uint(const nlohmann::json &obj, const char *key, const std::string &origin);
const nlohmann::json &get_member(const nlohmann::json &obj, const char *key, nlohmann::json::value_t type,
                                 const std::string &origin);

}  // namespace rover::io
