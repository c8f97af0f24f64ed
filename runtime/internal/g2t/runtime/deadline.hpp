#pragma once
// The time point `seconds` after `t0`, saturating: a budget of 1e6 s (11.6 days) or more, +inf included,
// gives time_point::max(), i.e. no deadline (converting it to clock ticks would overflow). Negative
// budgets give t0. The one place where a time budget (the planner's and the refiner's max_time_s) becomes
// a deadline.

#include <algorithm>
#include <chrono>

namespace g2t::runtime::detail {

inline std::chrono::steady_clock::time_point deadlineAfter(std::chrono::steady_clock::time_point t0, double seconds) {
  using Clock = std::chrono::steady_clock;
  if (!(seconds < 1e6)) return Clock::time_point::max();
  return t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(std::max(0.0, seconds)));
}

}  // namespace g2t::runtime::detail
