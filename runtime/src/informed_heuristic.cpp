#include "g2t/runtime/informed_heuristic.hpp"

#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/lookup_heuristic.hpp"
#include "axle_clearance.hpp"
#include "heading_obstacle_bound.hpp"
#include "float_bounds.hpp"
#include "parallel_for.hpp"
#include "g2t/model/thread_count.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>



namespace g2t::runtime {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

double maxHeadingRate(const schema::Library& lib) {
  schema::holdAllSamples(lib);  // every kept primitive's samples are read below
  double kappa = 0.0;
  for (std::size_t k = 0; k < lib.primitives.size(); ++k) {
    if (lib.primitives[k].reduced_away || schema::sampleCount(lib, k) < 2) continue;
    const schema::Primitive& p = schema::withSamples(lib, k);
    double turn = 0.0;
    for (std::size_t i = 1; i < p.samples(); ++i) {
      turn += std::remainder(p.state(i, 2) - p.state(i - 1, 2), 2 * M_PI);  // theta3 is state column 2
    }
    // Snap to the lattice: the change between the lattice headings plus the winding the samples show,
    // so that the bound holds for the lattice heading differences exactly (samples match to ~1e-3 rad).
    const double dlat = lib.lattice.heading_angles.at(p.end_heading) - lib.lattice.heading_angles.at(p.start_heading);
    turn = std::abs(dlat + 2 * M_PI * std::round((turn - dlat) / (2 * M_PI)));
    if (turn <= 1e-12) continue;
    if (!(p.length_m > 1e-9)) return kInf;
    kappa = std::max(kappa, turn / p.length_m);
  }
  return kappa;
}

InformedBounds::InformedBounds(const schema::Library& lib, const Heuristic& base,
                               const InformedHeuristicOptions& options)
    : InformedBounds(lib, base, options, maxHeadingRate(lib)) {}

InformedBounds::InformedBounds(const schema::Library& lib, const Heuristic& base,
                               const InformedHeuristicOptions& options, double kappa)
    : base_(&base), options_(options), scale_(std::min(1.0, lib.cost.backward_factor)),
      resolution_(lib.lattice.resolution_m), heading_angles_(lib.lattice.heading_angles) {
  kappa_ = kappa;
  heading_factor_ = (std::isfinite(kappa_) && kappa_ > 0.0) ? scale_ / kappa_ * (1.0 - 1e-9) : 0.0;
  headings_ = static_cast<int>(heading_angles_.size());
  if (options_.heading_bound && heading_factor_ > 0.0) {
    heading_bound_.resize(static_cast<std::size_t>(headings_) * headings_);
    for (int a = 0; a < headings_; ++a) {
      for (int b = 0; b < headings_; ++b) {
        const double dth = std::remainder(heading_angles_[b] - heading_angles_[a], 2 * M_PI);
        heading_bound_[static_cast<std::size_t>(a) * headings_ + b] = heading_factor_ * std::abs(dth);
      }
    }
  }
  const model::BodyRect& t = lib.vehicle.footprint.trailer;
  axle_inside_trailer_ = t.x_min <= 0.0 && t.x_max >= 0.0 && t.width > 0.0;
  trailer_ = t;
  table_ = dynamic_cast<const LookupTableHeuristic*>(&base);
  exact_below_ = table_ ? table_->costCap() * (1.0 - 1e-6) : 0.0;
}

InformedBounds::InformedBounds(const PrimitiveSet& set, const Heuristic& base,
                               const InformedHeuristicOptions& options, const schema::BoundTable* stored)
    : InformedBounds(set.library(), base, options, stored ? stored->heading_rate : maxHeadingRate(set.library())) {
  if (options.directions > 0) {
    directional_ = std::make_unique<DirectionalBound>(set, options.directions, options.construction_threads,
                                                      stored ? &stored->directional : nullptr);
  }
  if (options.lateral_offset_cells > 0) {
    lateral_ = std::make_unique<LateralBound>(set, options.lateral_offset_cells, options.construction_threads,
                                              stored ? &stored->lateral : nullptr);
  }
  set_ = &set;
  stored_ = stored != nullptr;
}

std::size_t InformedBounds::memoryBytes() const {
  std::size_t b = heading_bound_.capacity() * sizeof(double);
  if (lateral_) b += lateral_->bytes();
  if (directional_) b += directional_->memoryBytes();
  return b;
}

InformedHeuristic::InformedHeuristic(const schema::Library& lib, const Heuristic& base,
                                     const InformedHeuristicOptions& options)
    : owned_(std::make_unique<InformedBounds>(lib, base, options)), bounds_(owned_.get()) {
  initClearance();
}

InformedHeuristic::InformedHeuristic(const PrimitiveSet& set, const Heuristic& base,
                                     const InformedHeuristicOptions& options)
    : owned_(std::make_unique<InformedBounds>(set, base, options)), bounds_(owned_.get()) {
  initClearance();
}

InformedHeuristic::InformedHeuristic(const InformedBounds& bounds) : bounds_(&bounds) { initClearance(); }

InformedHeuristic::~InformedHeuristic() = default;

void InformedHeuristic::initClearance() {
  if (bounds_->options().axle_clearance) {
    clearance_ = std::make_unique<detail::AxleClearanceMap>(bounds_->trailer());
    corner_clearance_ = std::make_unique<detail::AxleClearanceMap>(detail::kCornerDiskRadius_m);
  }
}

DirectionalBound::DirectionalBound(const PrimitiveSet& set, int directions, int threads, const std::vector<float>* stored)
    : k_(directions) {
  threads = model::resolveThreadCount(threads);
  if (directions < 1 || directions > 1024) {
    throw std::invalid_argument("directional bound: directions = " + std::to_string(directions) +
                                " must be in [1, 1024]");
  }
  const schema::Library& lib = set.library();
  const std::vector<Motion>& motions = set.motions();
  alphas_ = set.alphaCount();
  starts_ = set.headingCount() * alphas_;  // start s = heading * alphas_ + alpha
  const double scale = std::min(1.0, lib.cost.backward_factor);
  scale_res_ = scale * lib.lattice.resolution_m;
  const double sw = lib.cost.direction_switch_cost;
  ux_.resize(k_);
  uy_.resize(k_);
  sux_.resize(k_);
  suy_.resize(k_);
  const std::size_t values = static_cast<std::size_t>(k_) * starts_ * 3 * starts_ * 3;
  // Nodes: (start index, last direction 1 forward / 2 backward) = 2 * starts_, plus the source (none).
  const int nodes = 2 * starts_;
  using Item = std::pair<double, int>;
  for (int k = 0; k < k_; ++k) {
    const double ang = 2 * M_PI * k / k_;
    ux_[k] = std::cos(ang);
    uy_[k] = std::sin(ang);
    sux_[k] = scale_res_ * ux_[k];
    suy_[k] = scale_res_ * uy_[k];
  }
  if (stored) {  // read in place: the library's table outlives the bound (set.library() must outlive it)
    if (stored->size() != values) {
      throw std::invalid_argument("directional bound: stored table of " + std::to_string(stored->size()) +
                                  " values, expected " + std::to_string(values));
    }
    table_ = stored->data();
    return;
  }
  d_.assign(values, std::numeric_limits<float>::infinity());
  table_ = d_.data();
  // One job per direction (each writes only its own k in d_).
  detail::parallelFor(static_cast<std::size_t>(k_), threads, [&] {
    auto scratch = std::make_shared<std::pair<std::vector<double>, std::vector<double>>>(
        std::vector<double>(nodes), std::vector<double>(motions.size()));
    return [&, scratch](std::size_t kk) {
      const int k = static_cast<int>(kk);
      std::vector<double>& dist = scratch->first;
      std::vector<double>& w = scratch->second;
      for (std::size_t m = 0; m < motions.size(); ++m) {
        // >= 0 up to round-off (cost >= scale length >= scale |d|); clamped, see estimate() for the margin.
        w[m] = std::max(0.0, motions[m].cost - scale_res_ * (motions[m].dx * ux_[k] + motions[m].dy * uy_[k]));
      }
      for (int src = 0; src < starts_; ++src) for (int last = 1; last < 3; ++last) {
        // Layout [start][last][goal][arrival][direction]: an estimate reads K contiguous values. Arrival 0
        // (any) includes the empty path (start class = goal class); 1 / 2 (the last motion forward /
        // backward) need at least one motion - estimate() answers 0 for from == goal itself.
        std::vector<double> best(static_cast<std::size_t>(starts_) * 3, kInf);
        auto at = [&](int goal, int arrival) -> double& { return best[static_cast<std::size_t>(goal) * 3 + arrival]; };
        at(src, 0) = 0.0;
        std::fill(dist.begin(), dist.end(), kInf);
        std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
        auto relaxFrom = [&](int s, int dir, double base) {
          for (uint32_t m = set.motionsBegin(s / alphas_, s % alphas_); m < set.motionsEnd(s / alphas_, s % alphas_);
               ++m) {
            const int nd = motions[m].direction > 0 ? 1 : 2;
            const double c = base + w[m] + ((dir != 0 && dir != nd) ? sw : 0.0);
            const int n = 2 * set.endIndexOf(motions[m]) + (nd - 1);
            if (c < dist[n]) {
              dist[n] = c;
              open.push({c, n});
            }
          }
        };
        relaxFrom(src, last, 0.0);
        while (!open.empty()) {
          const auto [c, n] = open.top();
          open.pop();
          if (c != dist[n]) continue;
          at(n / 2, 0) = std::min(at(n / 2, 0), c);
          at(n / 2, n % 2 + 1) = std::min(at(n / 2, n % 2 + 1), c);
          relaxFrom(n / 2, n % 2 + 1, c);
        }
        for (int goal = 0; goal < starts_; ++goal) {
          for (int arrival = 0; arrival < 3; ++arrival) {
            d_[(((static_cast<std::size_t>(src) * 3 + last) * starts_ + goal) * 3 + arrival) * k_ + k] =
                detail::floatDown(at(goal, arrival));
          }
        }
        if (last == 2) {  // no previous direction: the first motion is free either way, the min of the two
          for (int goal = 0; goal < starts_; ++goal) {
            for (int arrival = 0; arrival < 3; ++arrival) {
              auto slot = [&](int l) -> float& {
                return d_[(((static_cast<std::size_t>(src) * 3 + l) * starts_ + goal) * 3 + arrival) * k_ + k];
              };
              slot(0) = std::min(slot(1), slot(2));
            }
          }
        }
      }
    };
  });
}

double DirectionalBound::estimate(const LatticeState& from, const LatticeState& goal, int arrival, int last) const {
  if (from == goal) return 0.0;
  const int s = from.heading * alphas_ + from.alpha, g = goal.heading * alphas_ + goal.alpha;
  const double dx = static_cast<double>(goal.x) - from.x, dy = static_cast<double>(goal.y) - from.y;
  const float* d = table_ + (((static_cast<std::size_t>(s) * 3 + last) * starts_ + g) * 3 + arrival) * k_;
  // Four independent maxima (instruction-level parallelism; ~2x faster than one chain at K = 16).
  double b[4] = {0.0, 0.0, 0.0, 0.0};
  int k = 0;
  for (; k + 4 <= k_; k += 4) {
    for (int j = 0; j < 4; ++j) b[j] = std::max(b[j], dx * sux_[k + j] + dy * suy_[k + j] + d[k + j]);
  }
  for (; k < k_; ++k) b[0] = std::max(b[0], dx * sux_[k] + dy * suy_[k] + d[k]);
  const double best = std::max(std::max(b[0], b[1]), std::max(b[2], b[3]));
  if (!std::isfinite(best)) return best;
  // Margin for the clamped round-off in w and the float sums: far below any cost difference.
  return best - 1e-7 * (1.0 + best);
}

int InformedBounds::goalArrival(const CollisionChecker& checker, const LatticeState& goal) const {
  if (!set_) return 0;
  bool forward = false, backward = false;
  const std::vector<Motion>& motions = set_->motions();
  for (int h = 0; h < set_->headingCount() && !(forward && backward); ++h) {
    for (int a = 0; a < set_->alphaCount(); ++a) {
      for (uint32_t m = set_->motionsBegin(h, a); m < set_->motionsEnd(h, a); ++m) {
        const Motion& mo = motions[m];
        if (mo.end_heading != goal.heading || mo.end_alpha != goal.alpha) continue;
        bool& seen = mo.direction > 0 ? forward : backward;
        if (seen) continue;
        const LatticeState pred{goal.x - mo.dx, goal.y - mo.dy, static_cast<int16_t>(h), static_cast<int16_t>(a)};
        seen = checker.motionFree(pred, m);
      }
    }
  }
  if (forward && backward) return 0;
  if (forward) return 1;
  if (backward) return 2;
  return 3;
}

const OccupancyGrid& InformedHeuristic::fieldGrid(const OccupancyGrid& grid, const CollisionChecker* checker) {
  if (clearance_ && checker && &checker->grid() == &grid) return clearance_->prepare(*checker);
  return grid;
}

void InformedHeuristic::prepareMap(const OccupancyGrid& grid, const CollisionChecker* checker) {
  const InformedHeuristicOptions& o = bounds_->options();
  if (o.obstacle_distance && bounds_->axleInsideTrailer()) {
    field_.prepareMap(fieldGrid(grid, checker), bounds_->resolution(), o.obstacle_coarsening);
  }
}

bool InformedHeuristic::headingBoundFits(const CollisionChecker& checker) {
  const InformedHeuristicOptions& o = bounds_->options();
  if (o.heading_obstacle_nodes == 0 || !clearance_ || !bounds_->primitiveSet() || !bounds_->axleInsideTrailer()) {
    return false;
  }
  const OccupancyGrid& eroded = clearance_->prepare(checker);
  if (&eroded == &checker.grid()) return false;  // no erosion (radius 0): the disks would not be checked
  if (!(have_free_nodes_ && free_nodes_key_ == eroded.contentHash())) {
    free_nodes_ = detail::HeadingObstacleBound::freeNodes(eroded, bounds_->resolution(),
                                                          bounds_->primitiveSet()->headingCount());
    free_nodes_key_ = eroded.contentHash();
    have_free_nodes_ = true;
  }
  return free_nodes_ <= o.heading_obstacle_nodes;
}

bool InformedHeuristic::prepareHeadingBound(const CollisionChecker& checker, const LatticeState& start,
                                            const LatticeState& goal, std::chrono::steady_clock::time_point deadline) {
  heading_for_goal_ = false;
  if (!headingBoundFits(checker)) return false;
  const InformedHeuristicOptions& o = bounds_->options();
  const OccupancyGrid& eroded = clearance_->prepare(checker);
  if (!heading_) {  // per library; built here, at first use, not with the planner
    heading_ = std::make_unique<detail::HeadingObstacleBound>(*bounds_->primitiveSet(), bounds_->trailer(),
                                                              clearance_->radius(), bounds_->scale(),
                                                              corner_clearance_->radius());
  }
  const OccupancyGrid* corners = heading_->cornerRadius() > 0.0 ? &corner_clearance_->prepare(checker) : nullptr;
  heading_for_goal_ = heading_->compute(eroded, start, goal, o.heading_obstacle_nodes, deadline, corners);
  heading_goal_ = goal;
  return heading_for_goal_;
}

std::size_t InformedHeuristic::memoryBytes() const {
  return field_.memoryBytes() + (heading_ ? heading_->memoryBytes() : 0);
}

const detail::HeadingObstacleBound* InformedHeuristic::headingBound() const {
  return heading_for_goal_ ? heading_.get() : nullptr;
}

bool InformedHeuristic::prepare(const OccupancyGrid& grid, const LatticeState& goal, const CollisionChecker* checker) {
  const InformedHeuristicOptions& o = bounds_->options();
  heading_for_goal_ = false;  // per (start, goal): the staged search rebuilds it when needed
  uint64_t hash = grid.contentHash();
  if (!checker || !o.goal_arrival) {
    arrival_for_goal_ = false;
  } else if (!(arrival_for_goal_ && goal == arrival_goal_ && checker == arrival_checker_ && hash == arrival_grid_hash_)) {
    arrival_ = bounds_->goalArrival(*checker, goal);
    arrival_goal_ = goal;
    arrival_checker_ = checker;
    arrival_grid_hash_ = hash;
    arrival_for_goal_ = true;
  }
  if (!o.obstacle_distance || !bounds_->axleInsideTrailer()) {
    field_for_goal_ = false;
    return false;
  }
  const OccupancyGrid& fgrid = fieldGrid(grid, checker);
  hash = fgrid.contentHash();
  if (field_for_goal_ && hash == field_grid_hash_ && goal.x == field_goal_.x && goal.y == field_goal_.y) return false;
  field_for_goal_ = field_.compute(fgrid, bounds_->resolution(), bounds_->scale(), goal.x, goal.y, o.obstacle_coarsening);
  field_grid_hash_ = hash;
  field_goal_ = goal;
  return true;
}

double InformedHeuristic::estimate(const LatticeState& from, const LatticeState& goal) const {
  return estimateAfter(from, 0, goal);
}

double InformedHeuristic::estimateAfter(const LatticeState& from, int last, const LatticeState& goal) const {
  const int arrival = (arrival_for_goal_ && goal == arrival_goal_) ? arrival_ : 0;
  if (arrival == 3) return from == goal ? 0.0 : kInf;  // no motion into the goal is collision-free
  double e = bounds_->estimate(from, last, goal, arrival);
  if (field_for_goal_ && goal.x == field_goal_.x && goal.y == field_goal_.y) {
    e = std::max(e, field_.lowerBound(from.x, from.y));
  }
  if (heading_for_goal_ && goal == heading_goal_) e = std::max(e, heading_->lowerBound(from, last));
  return e;
}

double InformedBounds::estimate(const LatticeState& from, int last, const LatticeState& goal, int arrival) const {
  double e = 0.0;
  const double t = table_ ? table_->tableValue(from, goal) : kInf;
  if (t < exact_below_) {
    e = t;  // the exact free-space optimum: only the last direction or an arrival restriction can add to it
    if ((arrival != 0 || last != 0) && directional_) e = std::max(e, directional_->estimate(from, goal, arrival, last));
  } else {
    e = base_->estimate(from, goal);
    if (!heading_bound_.empty()) e = std::max(e, heading_bound_[static_cast<std::size_t>(from.heading) * headings_ + goal.heading]);
    if (directional_) e = std::max(e, directional_->estimate(from, goal, arrival, last));
    if (lateral_) e = std::max(e, lateral_->estimate(from, last, goal));
  }
  return e;
}

}  // namespace g2t::runtime
