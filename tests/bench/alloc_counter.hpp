// Counting global operator new (alloc_counter.cpp) and the shared helpers of
// the benchmark binaries.
#pragma once

#include <atomic>
#include <cstdint>

namespace rover_bench {

extern std::atomic<std::uint64_t> g_allocations;

inline std::uint64_t allocations() { return g_allocations.load(std::memory_order_relaxed); }

// A fixed pseudo-random sequence of primitive actions (0..3), the same in
// every binary, so that the C++-core and C-API step benchmarks step the same
// trajectories and differ only by the API.
constexpr unsigned kActionCount = 4096;  // a power of two

struct Actions {
    int a[kActionCount];
    constexpr Actions() : a() {
        std::uint64_t x = 0x9E3779B97F4A7C15ull;
        for (unsigned i = 0; i < kActionCount; ++i) {
            x = x * 6364136223846793005ull + 1442695040888963407ull;
            a[i] = static_cast<int>(x >> 62);
        }
    }
};

inline constexpr Actions kActions{};

}  // namespace rover_bench
