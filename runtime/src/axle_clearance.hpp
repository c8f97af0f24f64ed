#pragma once
/// @file axle_clearance.hpp
/// (internal) AxleClearanceMap: the part of a map where the trailer's rear axle can be at all, for the
/// obstacle-distance field (obstacle_field.hpp) and its connected components (issue 15).
///
/// Why. rho = min(width / 2, -x_min, x_max) of the trailer rectangle (its body frame: origin at the rear
/// axle) is the radius of the largest disk about the axle inside the rectangle. Along every plan the
/// collision checker passes, the closed trailer rectangle - on every point of the interpolated path the
/// swept footprints cover (swept_footprint.hpp, conservative) - touches no occupied (or off-map) cell,
/// so the axle stays farther than rho from every occupied cell square. A map cell c can hold such a
/// point only if D + (1/sqrt 2 - 1/2) res >= rho, D the distance from c's centre to the nearest occupied
/// cell centre (CollisionChecker::clearance2): for p in c and q0 that nearest cell,
/// dist(p, square q0) <= |p - centre(c)| + D - res / 2 <= res / sqrt 2 + D - res / 2. The eroded map
/// marks every other cell occupied; the axle's path lies in its free cells, so the obstacle field and
/// its components computed on it stay lower bounds / proofs of unreachability - and now know that a
/// 2.6 m trailer does not pass a 2 m gap.
///
/// State: rho per library (immutable after construction, shareable across threads); the eroded map per
/// map (prepare(), cached while the map is unchanged; not thread-safe across prepare()).

#include <cstdint>

#include "g2t/model/vehicle.hpp"
#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/occupancy_grid.hpp"

namespace g2t::runtime::detail {

class AxleClearanceMap {
 public:
  /// rho from the trailer rectangle; 0 (no erosion) when the axle is not inside it.
  explicit AxleClearanceMap(const model::BodyRect& trailer);
  /// The map eroded by a given radius (m, >= 0): the cells where the centre of a closed disk of that radius
  /// clear of every occupied cell can lie (same argument as above, for any disk).
  explicit AxleClearanceMap(double radius) : rho_(radius > 0.0 ? radius : 0.0) {}
  double radius() const { return rho_; }
  /// The eroded map for `checker`'s grid (same size, resolution and origin); the grid itself when rho is
  /// 0. Cached by the grid's content hash.
  const OccupancyGrid& prepare(const CollisionChecker& checker);

 private:
  double rho_ = 0.0;
  OccupancyGrid eroded_;
  uint64_t source_hash_ = 0;
  bool have_ = false;
};

}  // namespace g2t::runtime::detail
