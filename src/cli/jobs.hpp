// The command's one worker pool: independent jobs (a learner per seed, a
// learning run per arm and seed) spread over threads.
#pragma once

#include <cstddef>
#include <functional>

namespace rover_cli {

// Runs job(0) .. job(jobs - 1), up to `workers` at a time; the calling
// thread is one of the workers. A thread the system cannot start (a thread
// or memory limit) leaves its jobs to the others: each job's result must not
// depend on the thread that runs it. Every job runs even when another
// fails; the error of the lowest-numbered failed job is then rethrown.
void run_jobs(std::size_t jobs, unsigned workers, const std::function<void(std::size_t)> &job);

}  // namespace rover_cli
