// Replaces the global operator new/delete of the benchmark binaries with
// counting versions, so that a benchmark can report the allocations made
// inside its timed loop (allocs/iter; the hot paths must show 0).
//
// Only operator new is counted: Eigen allocates with malloc, but only when
// a matrix is made or resized, never in the loops measured here (the
// valgrind check in tests/bench/hotpath_check.sh counts every malloc).
#include "alloc_counter.hpp"

#include <cstdlib>
#include <new>

namespace rover_bench {
std::atomic<std::uint64_t> g_allocations{0};
}

namespace {
void *counted(std::size_t n) {
    rover_bench::g_allocations.fetch_add(1, std::memory_order_relaxed);
    if (n == 0) n = 1;
    for (;;) {
        if (void *p = std::malloc(n)) return p;
        std::new_handler h = std::get_new_handler();
        if (!h) throw std::bad_alloc();
        h();
    }
}
void *counted_aligned(std::size_t n, std::align_val_t al) {
    rover_bench::g_allocations.fetch_add(1, std::memory_order_relaxed);
    std::size_t a = static_cast<std::size_t>(al);
    if (a < sizeof(void *)) a = sizeof(void *);
    void *p = nullptr;
    if (posix_memalign(&p, a, n == 0 ? 1 : n) != 0) throw std::bad_alloc();
    return p;
}
}  // namespace

void *operator new(std::size_t n) { return counted(n); }
void *operator new[](std::size_t n) { return counted(n); }
void *operator new(std::size_t n, const std::nothrow_t &) noexcept {
    try {
        return counted(n);
    } catch (...) {
        return nullptr;
    }
}
void *operator new[](std::size_t n, const std::nothrow_t &) noexcept {
    try {
        return counted(n);
    } catch (...) {
        return nullptr;
    }
}
void *operator new(std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void *operator new[](std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void operator delete(void *p) noexcept { std::free(p); }
void operator delete[](void *p) noexcept { std::free(p); }
void operator delete(void *p, std::size_t) noexcept { std::free(p); }
void operator delete[](void *p, std::size_t) noexcept { std::free(p); }
void operator delete(void *p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void *p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void *p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void *p, std::size_t, std::align_val_t) noexcept { std::free(p); }
