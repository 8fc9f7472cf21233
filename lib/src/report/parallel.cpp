#include "parallel.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

namespace tubempc::report_detail {

int worker_threads(int requested, size_t jobs) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const size_t want = requested > 0 ? size_t(requested) : size_t(hw);
  return int(std::max<size_t>(1, std::min(want, jobs)));
}

std::exception_ptr parallel_for(size_t count, int threads, const std::function<void(size_t)>& job,
                                const std::function<void(size_t)>& progress) {
  std::atomic<size_t> next{0}, done{0};
  std::mutex mutex;
  std::exception_ptr error;
  auto worker = [&] {
    for (size_t i = next++; i < count; i = next++) {
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
      const size_t d = ++done;
      std::lock_guard<std::mutex> lock(mutex);
      progress(d);
    }
  };
  std::vector<std::thread> pool;
  const int n = int(std::max<size_t>(1, std::min(size_t(std::max(threads, 1)), count)));
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  return error;
}

}  // namespace tubempc::report_detail
