#pragma once
// Planner options for tests: no wall-clock limit (max_time_s = +inf), so that a test's outcome depends
// only on its inputs, never on the machine's load. Expansion and state limits keep their defaults (or the
// test's own). Tests of the time limit itself set max_time_s explicitly.

#include <limits>

#include "g2t/runtime/planner_options.hpp"

namespace g2t::test {

inline runtime::PlannerOptions untimed(runtime::PlannerOptions o = {}) {
  o.limits.max_time_s = std::numeric_limits<double>::infinity();
  return o;
}

}  // namespace g2t::test
