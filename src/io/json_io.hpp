// Reading, parsing and atomically writing the library's JSON files.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "model/params.hpp"

namespace rover::io {

// Whole file, refusing files over kMaxFileBytes; throws Error(ROVER_E_IO / ROVER_E_LIMIT).
std::string read_file(const std::string &path);

// Parse with the position of the first problem in the message; refuses
// nesting deeper than kMaxJsonDepth before building anything.
nlohmann::json parse(std::string_view text, const std::string &origin);

// Write to a new "<path>.tmp.<pid>.<n>" in the same directory (created with
// O_EXCL | O_NOFOLLOW, unique per call), flush and fsync, then rename over
// path, so that an interrupted or failed save never replaces a good file.
// max_bytes: the largest file its reader accepts (the JSON readers' limit
// unless a format says otherwise); a larger text is refused, nothing written.
void write_atomic(const std::string &path, const std::string &text, std::size_t max_bytes = kMaxFileBytes);

inline constexpr int kMaxJsonDepth = 32;

// Accessors that name the field in their errors.
double get_number(const nlohmann::json &obj, const char *key, const std::string &origin);
std::uint64_t get_uint(const nlohmann::json &obj, const char *key, const std::string &origin);
const nlohmann::json &get_member(const nlohmann::json &obj, const char *key, nlohmann::json::value_t type,
                                 const std::string &origin);

}  // namespace rover::io
