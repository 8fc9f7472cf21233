// The worker pool of the report runs (margins, sweeps): every index once, over `threads`
// threads (the caller's included; never more than there are jobs), the first exception kept
// with its type, a progress callback per finished job.
#pragma once

#include <cstddef>
#include <exception>
#include <functional>

namespace tubempc::report_detail {

// Runs job(i) for i = 0..count-1. After each job, progress(done) runs under a lock (done = jobs
// finished so far, 1..count). Returns the first exception a job threw (null if none), so that
// the caller rethrows it with its type (a full disk stays an IoError); the other jobs still run.
std::exception_ptr parallel_for(size_t count, int threads, const std::function<void(size_t)>& job,
                                const std::function<void(size_t)>& progress);

// The threads a run uses: `requested` (0: the machine's cores), never more than `jobs`.
int worker_threads(int requested, size_t jobs);

}  // namespace tubempc::report_detail
