#pragma once
/// @file thread_count.hpp
/// What a "threads" / "workers" option of 0 means, decided in one place for the factory and the runtime:
/// 0 = every hardware thread (std::thread::hardware_concurrency(), at least 1); n > 0 = n. Negative counts
/// are the caller's to reject (they name the option). Thread-safe.

#include <algorithm>
#include <thread>

namespace g2t::model {

/// requested > 0: requested; otherwise the machine's hardware threads (>= 1).
inline int resolveThreadCount(int requested) {
  return requested > 0 ? requested : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

}  // namespace g2t::model
