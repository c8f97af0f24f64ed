#pragma once
/// @file plan_checks.hpp
/// (private) Consistency checks the plan writers run before writing anything.

#include "g2t/io/plan_output.hpp"

namespace g2t::io::detail {

/// Throws std::invalid_argument when a primitive or sample direction is not +-1, a sample value is not
/// finite, or the arc length s decreases.
void checkReport(const PlanReport& report);

}  // namespace g2t::io::detail
