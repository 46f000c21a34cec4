#include "shaderlamps/core/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace shaderlamps {

int DefaultThreadCount() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void ParallelFor(size_t count, int num_threads, const std::function<void(size_t, size_t)>& f) {
  if (count == 0) return;
  size_t threads = num_threads > 0 ? size_t(num_threads) : size_t(DefaultThreadCount());
  threads = std::min(threads, count);
  if (threads == 1) {
    f(0, count);
    return;
  }
  // Chunks smaller than a thread's share balance uneven work (rays that miss are cheap);
  // at least one item each, so that a handful of items (projectors) spreads over the
  // threads too.
  const size_t chunk = std::max<size_t>(1, count / (threads * 8));
  std::atomic<size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  std::vector<std::thread> pool;
  for (size_t t = 0; t < threads; ++t) {
    pool.emplace_back([&] {
      try {
        while (true) {
          const size_t begin = next.fetch_add(chunk);
          if (begin >= count) break;
          f(begin, std::min(count, begin + chunk));
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = count;
      }
    });
  }
  for (auto& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace shaderlamps
