#pragma once
/// @file shooting.hpp
/// Final correction of a refined steering profile on the exact dynamics: the collocation solution's
/// piecewise-constant steering accelerations u_k are re-integrated with RK4 from the start and corrected
/// by Gauss-Newton (minimum-norm steps) until the end state meets the goal and omega stays 0 at every
/// switch. Backward driving is unstable, so the collocation's small truncation error grows along a
/// reversing segment; this step removes it. Sensitivities by forward-mode AD through RK4,
/// recomputed only when a chord step (old Jacobian) reduced the residual by less than 10x or was rejected.
/// A step that raises the residual's 2-norm is rejected (re-linearised at the accepted u, else halved).

#include <array>
#include <vector>

#include "g2t/model/vehicle.hpp"

namespace g2t::refine::detail {

struct ShootingPiece {
  int direction = 1;
  double duration_m = 0.0;
  double u = 0.0;
  bool switch_after = false;  ///< omega must be 0 at its end (a change of direction follows)
};

/// Corrects `pieces[].u` in place. Returns the number of Gauss-Newton steps tried (accepted or rejected, at
/// most max_steps); `pieces` get the accepted u with the smallest residual 2-norm (never worse than the
/// given u), and `residual` its largest end error (m or rad) including omega at the switches. If `states` is given, it gets the
/// state after every RK4 substep of the integration at the returned u (piece by piece; a piece of
/// duration d has max(1, ceil(d / substep_m)) equal substeps), so that a re-simulation need not repeat it.
int correctByShooting(const model::Geometry& g, const std::array<double, 7>& start, const std::array<double, 7>& goal,
                      double substep_m, int max_steps, double tolerance, std::vector<ShootingPiece>& pieces,
                      double* residual, std::vector<std::array<double, 7>>* states = nullptr);

}  // namespace g2t::refine::detail
