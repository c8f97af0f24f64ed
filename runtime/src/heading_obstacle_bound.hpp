#pragma once
/// @file heading_obstacle_bound.hpp
/// (internal) HeadingObstacleBound: an admissible, heading-aware obstacle bound - the cost of reaching one
/// goal in a relaxed lattice over (x, y, trailer heading) whose motions are the library's own, checked
/// against the map with disks inside the trailer body (issue 15; theory in runtime/README.md, "Heading-aware
/// obstacle bound").
///
/// Relaxation. A node is a lattice point with a trailer heading and the direction of the motion that
/// reached it (the equilibrium alpha is dropped); its edges are all motions of the library from that
/// heading (any alpha), at their costs plus the switch cost where the direction changes. A motion is
/// dropped only if at one of its stored samples a disk of radius rho (the eroded map's radius,
/// axle_clearance.hpp) centred on the centre line of the trailer (or of the truck, where such a disk fits
/// in it) has its centre in an occupied cell of the eroded map - then that body's rectangle meets an
/// occupied cell and the collision checker rejects the motion. Every collision-free lattice plan therefore
/// maps to a path of this graph with the same cost, so its distances are lower bounds.
///
/// Computation: a backward A* from the goal's nodes, guided by a consistent lower bound on the distance
/// from the start, stopped when the start node is settled and the open list's minimum F exceeds its
/// value by a margin, or after a node budget. Settled nodes keep their exact relaxed distance; any other
/// node v gets max(0, F - scale |start - v|) (a shortest path from v to the goal leaves the settled set
/// through an open node u: d(v) >= g(u) + h(u) - h(v) >= F - h(v)); +infinity when the open list ran
/// empty (v cannot reach the goal at all - a proof of no_path when v is the start).
///
/// State: the per-library motion records are immutable after construction; compute() fills the per-(map,
/// start, goal) arrays. lowerBound() is const and may run concurrently with itself, not with compute().

#include <chrono>
#include <cstdint>
#include <limits>
#include <vector>

#include "g2t/model/vehicle.hpp"
#include "g2t/runtime/lattice_state.hpp"
#include "g2t/runtime/occupancy_grid.hpp"
#include "g2t/runtime/primitive_set.hpp"

namespace g2t::runtime::detail {

/// Radius of the corner disks the planner's heading-aware bound checks (m): two 0.25 m checker cells; the
/// disk then leaves (sqrt 2 - 1) x 0.5 = 0.21 m of each body corner unchecked.
constexpr double kCornerDiskRadius_m = 0.5;

class HeadingObstacleBound {
 public:
  /// Over the motions of `set` (which must outlive the bound: compute() reads its samples again per map); `trailer` the trailer rectangle (body frame, origin at the rear axle), `rho`
  /// the disk radius the eroded map was made for (0: the bound is unusable, compute() returns false);
  /// `scale` = min(1, backward_factor). `corner_rho` > 0 adds disks of that radius in the corners of the
  /// three body rectangles (where they fit), checked on a second map eroded by corner_rho (compute()).
  HeadingObstacleBound(const PrimitiveSet& set, const model::BodyRect& trailer, double rho, double scale,
                       double corner_rho = 0.0);

  /// The backward search for `goal` on `eroded` (the map eroded by rho), guided towards `start`, settling
  /// at most `max_nodes` x-y-heading nodes' worth (each x-y-heading node has alphas x 2 directions of
  /// search nodes, so max_nodes x alphas x 2 of those) and stopping at `deadline` (the bound stays admissible wherever it stops).
  /// Returns false (bound empty: lowerBound gives 0) if the goal is off the map, the bounding box of the
  /// eroded map's free cells holds more than 8 M x-y-heading nodes, the lattice resolution is not an
  /// integer multiple of the map's (the planner's checker grid always is), or the bound is unusable.
  /// `corners`: the map eroded by corner_rho (same geometry as `eroded`), or null to skip the corner disks.
  bool compute(const OccupancyGrid& eroded, const LatticeState& start, const LatticeState& goal,
               std::size_t max_nodes,
               std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max(),
               const OccupancyGrid* corners = nullptr);
  /// The corner disks' radius (0: none).
  double cornerRadius() const { return corner_rho_; }

  /// Nodes of the relaxed lattice on `eroded` that a search can reach at most: lattice points (resolution
  /// `res`) in free eroded cells x `headings`; one pass over the lattice points. The planner builds the
  /// bound only where this fits the node budget, so that its search can run to the end (exact values or
  /// a proof).
  static std::size_t freeNodes(const OccupancyGrid& eroded, double res, int headings);

  bool valid() const { return valid_; }
  /// Lower bound (m) on the cost of any collision-free lattice plan from `s`, reached by a motion of
  /// direction `last` (0 none, 1 forward, 2 backward), to the goal (0 off the map or without a bound;
  /// +infinity if no plan exists).
  double lowerBound(const LatticeState& s, int last = 0) const;
  /// Whether compute() proved that the start cannot reach the goal.
  bool startUnreachable() const { return valid_ && lowerBound(start_) == std::numeric_limits<double>::infinity(); }

  /// Nodes the last compute() settled; for benchmarks and tests.
  std::size_t settled() const { return settled_; }
  /// Heap memory, bytes: per library the edges and members (~0.1 MB for the paper library), per map the
  /// padded maps and 4 B per disk centre (2.65 M of them for the paper library: 10.6 MB), per compute() 4 B
  /// per node of the free cells' bounding box. The samples the points are made from belong to the library
  /// (schema::holdAllSamples) and are not counted.
  std::size_t memoryBytes() const {
    return g_.capacity() * sizeof(float) + edges_.capacity() * sizeof(Edge) + members_.capacity() * sizeof(Member) +
           padded_.capacity() + offsets_.capacity() * sizeof(int32_t) + padded_corners_.capacity();
  }

 private:
  struct Member {  // one motion of an edge
    float cost;                       // m, rounded down
    uint32_t point_begin, point_end;  // its disk centres: indices into offsets_
    uint32_t corner_begin, corner_end;  // its corner disk centres, likewise
  };
  struct Edge {  // the motions with one (start heading, displacement, end heading, direction), reversed
    int16_t dx, dy;  // lattice cells, start to end
    int16_t from_class;  // start heading * alphas + start alpha
    float cost;                         // the cheapest member's
    uint32_t member_begin, member_end;  // into members_, by increasing cost
  };
  bool memberFree(const Member& m, int32_t sx, int32_t sy) const;
  /// The padded maps and every disk centre's offset into them for `eroded` (cached per map); false if the
  /// lattice resolution is not an integer multiple of the map's.
  bool prepareOffsets(const OccupancyGrid& eroded, const OccupancyGrid* corners);
  /// Motion mi's disk centres (x, y pairs, m from its start lattice point) at its checked samples: the
  /// centre-line disks of trailer and truck into `centres`, the corner disks into `corners`.
  void motionPoints(uint32_t mi, std::vector<double>& centres, std::vector<double>& corners) const;
  /// Sets x0_, y0_, nx_, ny_ to the free eroded cells' lattice-point bounding box; false if there is none.
  bool freeBox(const OccupancyGrid& eroded);
  /// Node (x, y, class c = heading * alphas + alpha, direction d of the motion that reached it: 0 forward,
  /// 1 backward).
  std::size_t index(int32_t x, int32_t y, int c, int d) const {
    return ((static_cast<std::size_t>(y - y0_) * nx_ + (x - x0_)) * classes() + c) * 2 + d;
  }
  int classes() const { return headings_ * alphas_; }
  double nodeValue(std::size_t i, const LatticeState& s) const;

  /// Lower bound on the relaxed distance from the start to (x, y, h): the directional potential bound of
  /// informed_heuristic.hpp item 3 over the heading graph (no alpha, no switch costs) - consistent.
  double fromStart(int32_t x, int32_t y, int h) const;
  void buildDirectional(const PrimitiveSet& set);

  int headings_ = 0, alphas_ = 0;
  double res_ = 0.0, scale_ = 0.0;
  static constexpr int kDirections = 16;
  double ux_[kDirections], uy_[kDirections];  // scale * res * unit direction k
  std::vector<double> dir_;                    // [start heading][heading][k]: cheapest sum of c - scale d.u, m
  bool usable_ = false;
  float switch_cost_ = 0.0f;           // m, rounded down
  std::vector<Edge> edges_;            // grouped by (end heading, direction: 0 forward, 1 backward)
  std::vector<uint32_t> edge_offsets_; // size 2 classes + 1, by (end class, direction)
  std::vector<Member> members_;
  const PrimitiveSet* set_ = nullptr;
  std::vector<double> trailer_along_, truck_along_;  // disk centres on the bodies' centre lines, m (truck: none if it does not fit)
  std::vector<std::pair<double, double>> corners_trailer_, corners_dolly_, corners_truck_;  // body frame, m
  std::size_t points_ = 0;             // disk centres of all motions (motionPoints)
  double extent_ = 0.0;                // largest |coordinate| of a disk centre, m

  // Per map (cached): with lattice resolution / map resolution an integer k, the eroded map padded by
  // pad_ occupied cells, and every point as an offset into it from its start lattice point's cell.
  int k_ = 0, pad_ = 0, pw_ = 0;
  int64_t phase_x_ = 0, phase_y_ = 0;  // cell of lattice point 0 in the padded map
  std::vector<uint8_t> padded_, padded_corners_;  // the eroded maps, padded; the second empty without corners
  std::vector<int32_t> offsets_;
  uint64_t offsets_key_ = 0, corners_key_ = 0;
  bool have_offsets_ = false;

  // Per compute().
  double corner_rho_ = 0.0;
  bool valid_ = false;
  int32_t x0_ = 0, y0_ = 0, nx_ = 0, ny_ = 0;  // the lattice points of the eroded map's free cells' bounding box
  LatticeState start_{};
  std::vector<float> g_;  // relaxed distance to the goal (m, rounded down), +inf unseen; negated when settled
  double frontier_ = 0.0;        // F: the open list's minimum f at the stop (+inf when it ran empty)
  std::size_t settled_ = 0;
};

}  // namespace g2t::runtime::detail
