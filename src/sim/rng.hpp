// The random stream of one episode: PCG32 keyed by (seed, episode, domain).
//
// Every number the model draws is one 32-bit output of pcg32 (O'Neill's
// XSH-RR 64/32 generator), converted by the exact integer rules below, so an
// episode is the same on every platform and compiler (std:: distributions are
// implementation-defined and are never used).
#pragma once

#include <pcg_random.hpp>
#include <cstdint>

namespace rover {

// Separate streams for the environment and for a learner's exploration, so
// that exploring never shifts the draws of the world.
enum class Stream : std::uint64_t { environment = 0, exploration = 1 };

inline std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

namespace detail {
// pcg-cpp keeps the state and the increment protected and offers only a text
// stream to read them; a member pointer taken through a derived class is the
// standard way to reach them without that detour (no object of this type is
// ever made).
struct Pcg32Access : pcg32 {
    static constexpr auto state() { return &Pcg32Access::state_; }
    static constexpr auto increment() { return &Pcg32Access::inc_; }
};
}  // namespace detail

class Rng {
public:
    void seed(std::uint64_t seed, std::uint64_t episode, Stream stream) {
        std::uint64_t k = splitmix64(splitmix64(seed) ^ static_cast<std::uint64_t>(stream));
        std::uint64_t state = splitmix64(k ^ episode);
        std::uint64_t sequence = splitmix64(state ^ 0xD1B54A32D192ED03ull);
        gen_.seed(state, sequence);
    }

    std::uint32_t next() { return gen_(); }

    // Uniform on [0, 1): the output times 2^-32.
    double uniform() { return static_cast<double>(next()) * (1.0 / 4294967296.0); }

    // Uniform integer in [0, n): floor(output * n / 2^32).
    std::uint32_t below(std::uint32_t n) {
        return static_cast<std::uint32_t>((static_cast<std::uint64_t>(next()) * n) >> 32);
    }

    // The generator's full position (PCG's 64-bit state and odd increment),
    // for saving a simulator and restoring it exactly (rover_sim_save_state).
    struct Raw {
        std::uint64_t state;
        std::uint64_t increment;
    };

    Raw raw() const { return {gen_.*detail::Pcg32Access::state(), gen_.*detail::Pcg32Access::increment()}; }

    // The caller guarantees an odd increment (as PCG requires).
    void set_raw(const Raw &r) {
        gen_.*detail::Pcg32Access::state() = r.state;
        gen_.*detail::Pcg32Access::increment() = r.increment;
    }

private:
    pcg32 gen_;
};

}  // namespace rover
