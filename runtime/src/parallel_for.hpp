#pragma once
// A minimal parallel loop for the runtime's per-library and per-map builds (swept footprints, the
// heuristic's bounds; internal): items are handed out in chunks from an atomic counter; each worker makes
// its own scratch state; the first exception a worker throws is rethrown on the calling thread after all
// workers have stopped.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace g2t::runtime::detail {

/// Calls make_body() once per worker (threads workers, the caller included) and the returned
/// body(i) for every i in [0, n) exactly once, in unspecified order and threads.
template <typename MakeBody>
void parallelFor(std::size_t n, int threads, MakeBody&& make_body) {
  constexpr std::size_t kChunk = 8;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    try {
      auto body = make_body();
      while (!failed.load(std::memory_order_relaxed)) {
        const std::size_t first = next.fetch_add(kChunk);
        if (first >= n) return;
        for (std::size_t i = first; i < std::min(first + kChunk, n); ++i) body(i);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  const std::size_t useful = (n + kChunk - 1) / kChunk;
  const int count = static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(std::max(threads, 1), useful)));
  std::vector<std::thread> pool;
  for (int t = 1; t < count; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace g2t::runtime::detail
