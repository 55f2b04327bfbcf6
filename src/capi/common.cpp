// Errors, status names and versions.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "capi/capi.hpp"
#include "util/escape.hpp"

namespace rover::capi {

thread_local char last_error[2048] = "";

// The messages quote input (file names, keys, field values): control bytes
// and bytes that are not UTF-8 are escaped here too, as a last line behind
// the quoting at each site, so rover_last_error() is always safe to print.
void set_error(const char *message) noexcept { util::sanitize_into(last_error, sizeof last_error, message); }

void set_error(const char *function, const char *message) noexcept {
    char raw[sizeof last_error];
    std::snprintf(raw, sizeof raw, "%s: %s", function, message ? message : "");
    util::sanitize_into(last_error, sizeof last_error, raw);
}

void check_episodes(std::uint64_t episodes, std::uint64_t min_episodes) {
    if (episodes < min_episodes || episodes > ROVER_MAX_EPISODES) {
        fail(ROVER_E_INVALID_ARGUMENT, "episodes = " + std::to_string(episodes) + " is outside [" +
                                           std::to_string(min_episodes) + ", " + std::to_string(ROVER_MAX_EPISODES) + "]");
    }
}

void check_struct_version(unsigned version, unsigned known, const char *type) {
    if (version == 0) {
        fail(ROVER_E_INVALID_ARGUMENT, std::string(type) + " has version 0: initialise it with its _INIT macro or _init() function");
    }
    if (version > known) {
        fail(ROVER_E_INVALID_ARGUMENT, std::string(type) + " version " + std::to_string(version) +
                                           " is newer than this library knows (" + std::to_string(known) +
                                           "): the program was built against newer headers");
    }
}

void check_threads(std::uint32_t threads) {
    if (threads > ROVER_MAX_THREADS) {
        fail(ROVER_E_INVALID_ARGUMENT, "threads = " + std::to_string(threads) + " is outside [0, " +
                                           std::to_string(ROVER_MAX_THREADS) + "] (0: one per core)");
    }
}

void fill_report(const io::LoadReport &from, rover_load_report &to) noexcept {
    to.model_mismatch = from.model_mismatch ? 1 : 0;
    to.file_fingerprint = from.file_fingerprint;
    to.model_fingerprint = from.model_fingerprint;
    std::snprintf(to.message, sizeof to.message, "%s", from.warning.c_str());
}

void to_c(const Summary &s, rover_summary &out) {
    out.episodes = s.episodes;
    out.mean = s.mean;
    out.sd = s.sd;
    out.se = s.se;
    out.min = s.min;
    out.max = s.max;
}

Summary from_c(const rover_summary &s, const char *name) {
    if (!std::isfinite(s.mean) || !std::isfinite(s.sd) || s.sd < 0.0) {
        fail(ROVER_E_INVALID_ARGUMENT, std::string("summary '") + name + "' has a non-finite mean or an invalid sd");
    }
    return Summary{s.episodes, s.mean, s.sd, s.se, s.min, s.max};
}

}  // namespace rover::capi

extern "C" {

const char *rover_last_error(void) { return rover::capi::last_error; }

void rover_clear_error(void) { rover::capi::last_error[0] = '\0'; }

const char *rover_status_name(int status) {
    switch (status) {
        case ROVER_OK: return "ROVER_OK";
        case ROVER_E_INVALID_ARGUMENT: return "ROVER_E_INVALID_ARGUMENT";
        case ROVER_E_PARSE: return "ROVER_E_PARSE";
        case ROVER_E_IO: return "ROVER_E_IO";
        case ROVER_E_NO_MEMORY: return "ROVER_E_NO_MEMORY";
        case ROVER_E_MISMATCH: return "ROVER_E_MISMATCH";
        case ROVER_E_STATE: return "ROVER_E_STATE";
        case ROVER_E_CANCELLED: return "ROVER_E_CANCELLED";
        case ROVER_E_CALLBACK: return "ROVER_E_CALLBACK";
        case ROVER_E_LIMIT: return "ROVER_E_LIMIT";
        case ROVER_E_INTERNAL: return "ROVER_E_INTERNAL";
        default: return "ROVER_E_UNKNOWN";
    }
}

uint32_t rover_version_number(void) { return ROVER_VERSION_NUMBER; }

const char *rover_version_string(void) { return ROVER_VERSION_STRING; }

uint32_t rover_abi_version(void) { return ROVER_ABI_VERSION; }

int rover_check_version(uint32_t abi_version, uint32_t version_number) {
    if (abi_version == ROVER_ABI_VERSION && version_number <= ROVER_VERSION_NUMBER) return ROVER_OK;
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "the application was built against rover-mdp headers of ABI %u, release %u, but the loaded "
                  "library is ABI %u, release %u (%s)",
                  static_cast<unsigned>(abi_version), static_cast<unsigned>(version_number),
                  static_cast<unsigned>(ROVER_ABI_VERSION), static_cast<unsigned>(ROVER_VERSION_NUMBER),
                  ROVER_VERSION_STRING);
    rover::capi::set_error("rover_check_version", msg);
    return ROVER_E_MISMATCH;
}

}  // extern "C"
