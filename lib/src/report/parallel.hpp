// The worker pool of the report runs (margins, sweeps): every index once, over `threads`
// threads (the caller's included), the first exception kept, a progress callback per finished job.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace tubempc::report_detail {

// Runs job(i) for i = 0..count-1. After each job, progress(done) runs under a lock (done = jobs
// finished so far, 1..count). Returns the message of the first exception a job threw ("" if none);
// the other jobs still run.
std::string parallel_for(size_t count, int threads, const std::function<void(size_t)>& job,
                         const std::function<void(size_t)>& progress);

}  // namespace tubempc::report_detail
