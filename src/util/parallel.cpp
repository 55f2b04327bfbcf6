#include "util/parallel.hpp"

#include <new>
#include <system_error>

namespace rover {

unsigned resolve_threads(unsigned requested) {
    if (requested != 0) return requested;
    unsigned hw = std::thread::hardware_concurrency();
    return hw == 0 ? 1 : hw;
}

ThreadTeam::ThreadTeam(unsigned threads) {
    // As in parallel_blocks: a thread the system refuses leaves its share
    // of the work to the others.
    try {
        workers_.reserve(threads > 1 ? threads - 1 : 0);
        for (unsigned t = 1; t < threads; ++t) workers_.emplace_back([this] { loop(); });
    } catch (const std::system_error &) {
    } catch (const std::bad_alloc &) {
    }
}

ThreadTeam::~ThreadTeam() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        quit_ = true;
    }
    go_.notify_all();
    for (auto &th : workers_) th.join();
}

void ThreadTeam::run_erased(std::uint64_t blocks, Call call, void *fn) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        blocks_ = blocks;
        call_ = call;
        fn_ = fn;
        next_.store(0, std::memory_order_relaxed);
        stop_.store(false, std::memory_order_relaxed);
        error_ = nullptr;
        busy_ = static_cast<unsigned>(workers_.size());
        ++round_;
    }
    go_.notify_all();
    work();
    std::exception_ptr error;
    {
        // fn lives in the caller's frame: no worker may still be in the round.
        std::unique_lock<std::mutex> lock(mutex_);
        done_.wait(lock, [this] { return busy_ == 0; });
        error = error_;
        error_ = nullptr;
    }
    if (error) std::rethrow_exception(error);
}

void ThreadTeam::work() {
    for (;;) {
        if (stop_.load(std::memory_order_relaxed)) return;
        const std::uint64_t b = next_.fetch_add(1, std::memory_order_relaxed);
        if (b >= blocks_) return;
        try {
            call_(fn_, b);
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex_);
            if (!error_) error_ = std::current_exception();
            stop_.store(true, std::memory_order_relaxed);
        }
    }
}

void ThreadTeam::loop() {
    std::uint64_t seen = 0;
    for (;;) {
        {
            std::unique_lock<std::mutex> lock(mutex_);
            go_.wait(lock, [&] { return quit_ || round_ != seen; });
            if (quit_) return;
            seen = round_;
        }
        work();
        bool last;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            last = --busy_ == 0;
        }
        if (last) done_.notify_one();
    }
}

}  // namespace rover
