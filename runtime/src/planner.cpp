#include "g2t/runtime/planner.hpp"

#include "g2t/runtime/planner_access.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "checker_grid.hpp"
#include "g2t/runtime/deadline.hpp"
#include "g2t/model/body_poses.hpp"
#include "g2t/runtime/astar.hpp"
#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/heuristic.hpp"
#include "g2t/runtime/informed_heuristic.hpp"
#include "g2t/runtime/lookup_heuristic.hpp"
#include "g2t/runtime/vehicle_state.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/runtime/swept_footprint.hpp"
#include "g2t/runtime/stored_tables.hpp"
#include "staged_search.hpp"
#include "weighted_heuristic.hpp"

namespace g2t::runtime {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::unique_ptr<const Heuristic> makeHeuristic(const schema::Library& lib, bool use_table) {
  if (use_table && lib.heuristic) return std::make_unique<LookupTableHeuristic>(lib);
  return std::make_unique<EuclideanHeuristic>(lib);
}

double resolveCheckerResolution(const schema::Library& lib, double requested) {
  const double r = lib.lattice.resolution_m;
  if (requested == 0.0) return 0.5 * r;
  const double k = std::round(r / requested);
  if (!(std::isfinite(requested) && requested > 0.0) || k < 1.0 || std::abs(r / requested - k) > 1e-9 * k) {
    throw std::invalid_argument("planning context: checker_resolution_m = " + std::to_string(requested) +
                                " must divide the lattice resolution " + std::to_string(r) +
                                " m (0: half of it)");
  }
  return r / k;
}

/// Lower bound on the smallest distance, m, from the rig's own rectangles at the path samples to an occupied
/// cell or the outside of the map (PlanResult::clearance_m): boundary points of each rectangle at most c
/// apart (the nearest obstacle to a convex body outside it is nearest to its boundary; every boundary point
/// is within c / 2 of a sampled one), each charged the checker's distance transform at its cell minus
/// sqrt 2 c (the point may sit anywhere in its cell, the nearest occupied cell anywhere around its centre):
/// clearance >= min (sqrt(clearance2) - sqrt 2 - 1/2) c. The checker grid over-approximates the map, which
/// only lowers the figure. Off the checker grid: 0.
double pathClearance(const model::VehicleParams& v, const CollisionChecker& checker, const std::vector<PathSample>& path) {
  const OccupancyGrid& g = checker.grid();
  const double c = g.resolution();
  const double kZeroClearance2 = (std::sqrt(2.0) + 0.5) * (std::sqrt(2.0) + 0.5);
  double best2 = std::numeric_limits<double>::infinity();  // smallest clearance2 seen, cells^2
  for (const PathSample& q : path) {
    model::Pose<double> pose;
    pose << q.x3, q.y3, q.theta3, q.beta3, q.beta2;
    const model::FootprintPolygons fp = model::footprintPolygons(v, pose);
    for (const auto* corners : {&fp.trailer, &fp.dolly, &fp.truck}) {
      // Pruning that cannot change the result: a boundary point q is within R (half the diagonal) of the
      // centre p0, so its cell centre is within R + sqrt 2 c of p0's and sqrt(clearance2(q)) >=
      // sqrt(clearance2(p0)) - R / c - sqrt 2; skip the rectangle when that is no better than the best.
      const double px = 0.25 * ((*corners)[0].x + (*corners)[1].x + (*corners)[2].x + (*corners)[3].x);
      const double py = 0.25 * ((*corners)[0].y + (*corners)[1].y + (*corners)[2].y + (*corners)[3].y);
      const int cx = g.cellX(px), cy = g.cellY(py);
      if (cx >= 0 && cy >= 0 && cx < g.width() && cy < g.height() && std::isfinite(best2)) {
        const double reach = std::hypot((*corners)[0].x - px, (*corners)[0].y - py) / c + std::sqrt(2.0);
        const double lower = std::sqrt(static_cast<double>(checker.clearance2(cx, cy))) - reach;
        if (lower > 0.0 && lower * lower >= best2) continue;
      }
      for (int k = 0; k < 4; ++k) {
        const auto& a = (*corners)[k];
        const auto& b = (*corners)[(k + 1) % 4];
        const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / c)));
        for (int i = 0; i < n; ++i) {
          const double t = static_cast<double>(i) / n;
          const int ix = g.cellX(a.x + t * (b.x - a.x)), iy = g.cellY(a.y + t * (b.y - a.y));
          if (ix < 0 || iy < 0 || ix >= g.width() || iy >= g.height()) return 0.0;
          best2 = std::min(best2, static_cast<double>(checker.clearance2(ix, iy)));
          if (best2 <= kZeroClearance2) return 0.0;  // the bound below is 0 already
        }
      }
    }
  }
  if (!std::isfinite(best2)) return 0.0;
  return std::max(0.0, (std::sqrt(best2) - std::sqrt(2.0) - 0.5) * c);
}

std::unique_ptr<Heuristic> makeWeighted(const Heuristic& h, double w) {
  if (!(std::isfinite(w) && w >= 1.0)) {
    throw std::invalid_argument("planner: suboptimality_bound = " + std::to_string(w) + " must be finite and >= 1");
  }
  if (w == 1.0) return nullptr;
  return std::make_unique<detail::WeightedHeuristic>(h, w);
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// PlanningContext

PlanningContext::PlanningContext(const schema::Library& lib, const ContextOptions& options)
    : lib_(&lib), options_(options) {
  checker_resolution_m_ = resolveCheckerResolution(lib, options.checker_resolution_m);
  set_ = std::make_unique<PrimitiveSet>(lib, options.validation);
  base_heuristic_ = makeHeuristic(lib, options.use_lookup_table);
  // The library's stored bound tables when they are the ones these options give, else computed now.
  bounds_ = std::make_unique<InformedBounds>(*set_, *base_heuristic_, options.informed,
                                             storedBoundsFor(*set_, options.informed));
  // The table for the checker grid: resolution c, a cell corner on the lattice (and world) origin.
  // The library's stored table when it is the one these options give, else built now.
  footprints_ = footprintTableFor(*set_, checker_resolution_m_, options.footprint);
}

PlanningContext::PlanningContext(std::shared_ptr<const schema::Library> lib, const ContextOptions& options)
    : PlanningContext(lib ? *lib : throw std::invalid_argument("planning context: null library"), options) {
  owned_ = std::move(lib);
}

PlanningContext::~PlanningContext() = default;

bool PlanningContext::footprintsStored() const { return footprints_->stored(); }

bool PlanningContext::boundsStored() const { return bounds_->stored(); }

schema::FootprintTable storedFootprintTable(const schema::Library& lib, const ContextOptions& options) {
  const double c = resolveCheckerResolution(lib, options.checker_resolution_m);
  const PrimitiveSet set(lib, options.validation);
  return SweptFootprints(set, c, 0.0, 0.0, options.footprint).toStored(footprintTableKey(set, c, options.footprint));
}

std::size_t PlanningContext::memoryBytes() const {
  return set_->motions().capacity() * sizeof(Motion) + bounds_->memoryBytes() + footprints_->memoryBytes();
}

// ---------------------------------------------------------------------------------------------------------
// Planner

/// One planner's mutable state: search buffers, the prepared map, the per-goal heuristic.
struct Planner::State {
  explicit State(const PlanningContext& ctx, const SearchOptions& o)
      : heuristic(internal::Access::bounds(ctx)),
        weighted(makeWeighted(heuristic, o.suboptimality_bound)),
        search(internal::Access::primitives(ctx), weighted ? *weighted : static_cast<const Heuristic&>(heuristic),
               o.limits) {
    search.setLazy(o.lazy_edges);
  }
  InformedHeuristic heuristic;
  std::unique_ptr<Heuristic> weighted;  // w x heuristic when suboptimality_bound > 1, else null
  AStarSearch search;
  // The prepared map: key, checker grid (when the map is not checker-aligned), checker, field masks.
  const OccupancyGrid* grid = nullptr;
  const uint8_t* cells = nullptr;
  uint64_t hash = 0;
  std::optional<OccupancyGrid> checker_grid;
  std::unique_ptr<CollisionChecker> checker;
  bool field_masks = false;

  void forgetMap() {
    grid = nullptr;
    cells = nullptr;
    hash = 0;
    checker.reset();
    checker_grid.reset();
    field_masks = false;
    heuristic.forget();
  }
  /// Brings the per-map work up to date for `g`, stopping (false) once `deadline` has passed; finished
  /// steps are kept.
  bool prepareMap(const PlanningContext& ctx, const OccupancyGrid& g, Clock::time_point deadline);
};

bool Planner::State::prepareMap(const PlanningContext& ctx, const OccupancyGrid& g, Clock::time_point deadline) {
  const uint64_t h = g.contentHash();
  if (grid != &g || cells != g.cells().data() || hash != h) {
    forgetMap();
    grid = &g;
    cells = g.cells().data();
    hash = h;
  }
  if (!checker) {
    const bool aligned = detail::isCheckerAligned(g, ctx.checkerResolution());
    if (!aligned && !checker_grid) {
      checker_grid = detail::conservativeCheckerGrid(g, ctx.checkerResolution(), deadline);
      if (!checker_grid) return false;
    }
    checker = std::make_unique<CollisionChecker>(internal::Access::footprints(ctx), aligned ? g : *checker_grid);
    if (Clock::now() > deadline) return false;
  }
  if (!field_masks) {
    heuristic.prepareMap(g, checker.get());  // the obstacle field reads the map itself (any resolution)
    field_masks = true;
  }
  return Clock::now() <= deadline;
}

Planner::Planner(const PlanningContext& context, const SearchOptions& options)
    : context_(&context), options_(options), state_(std::make_unique<State>(context, options)) {
  if (!(std::isfinite(options.path_spacing_m) && options.path_spacing_m > 0.0)) {
    throw std::invalid_argument("planner: path_spacing_m = " + std::to_string(options.path_spacing_m) +
                                " must be positive");
  }
}

Planner::Planner(const schema::Library& lib, const PlannerOptions& options)
    : owned_context_(std::make_unique<PlanningContext>(lib, static_cast<const ContextOptions&>(options))),
      context_(owned_context_.get()),
      options_(options),
      state_(std::make_unique<State>(*context_, options)) {
  if (!(std::isfinite(options.path_spacing_m) && options.path_spacing_m > 0.0)) {
    throw std::invalid_argument("planner: path_spacing_m = " + std::to_string(options.path_spacing_m) +
                                " must be positive");
  }
}

Planner::~Planner() = default;

const Heuristic& internal::Access::heuristic(const Planner& p) { return p.state_->heuristic; }
void internal::Access::forgetGoalCache(Planner& p) { p.state_->heuristic.forget(); }
void internal::Access::forgetMapCache(Planner& p) { p.state_->forgetMap(); }

void Planner::prepareMap(const OccupancyGrid& grid) { state_->prepareMap(*context_, grid, Clock::time_point::max()); }

const CollisionChecker& internal::Access::checkerFor(Planner& p, const OccupancyGrid& grid) {
  p.prepareMap(grid);
  return *p.state_->checker;
}

std::size_t Planner::memoryBytes() const {
  const State& s = *state_;
  std::size_t b = s.heuristic.memoryBytes();
  if (s.checker) b += s.checker->memoryBytes();
  if (s.checker_grid) b += s.checker_grid->cells().capacity();
  return b;
}

PlanResult Planner::plan(const OccupancyGrid& grid, const ContinuousState& start, const ContinuousState& goal) {
  const schema::Library& lib = context_->library();
  const model::VehicleParams& v = lib.vehicle;
  const std::string start_problem = goalPoseProblem({start.x3, start.y3, start.theta3, start.alpha_e}, v);
  const std::string goal_problem = goalPoseProblem({goal.x3, goal.y3, goal.theta3, goal.alpha_e}, v);
  if (!start_problem.empty() || !goal_problem.empty()) {
    PlanResult r;
    r.status = start_problem.empty() ? PlanStatus::kInvalidGoal : PlanStatus::kInvalidStart;
    r.reason = start_problem.empty() ? "goal: " + goal_problem : "start: " + start_problem;
    return r;
  }
  const SnapResult s = snapToLattice(lib.lattice, start);
  const SnapResult g = snapToLattice(lib.lattice, goal);
  PlanResult r = plan(grid, s.state, g.state);
  r.start = s;
  r.goal = g;
  return r;
}

PlanResult Planner::plan(const OccupancyGrid& grid, const LatticeState& start, const LatticeState& goal) {
  const auto t0 = Clock::now();
  const double budget = options_.limits.max_time_s;
  const auto deadline = detail::deadlineAfter(t0, budget);
  const schema::Library& lib = context_->library();
  State& st = *state_;
  PlanResult r;
  r.suboptimality_bound = options_.suboptimality_bound;
  r.start.state = start;
  r.goal.state = goal;
  const bool map_ready = st.prepareMap(*context_, grid, deadline);
  r.map_prepare_s = secondsSince(t0);
  if (!map_ready) {
    r.status = PlanStatus::kLimitReached;
    return r;
  }
  const auto t1 = Clock::now();
  st.heuristic.prepare(grid, goal, st.checker.get());
  r.heuristic_prepare_s = secondsSince(t1);
  SearchResult sr = detail::stagedSearch(st.search, st.heuristic, *st.checker, start, goal, budget - secondsSince(t0));
  r.status = sr.status;
  r.stats = sr.stats;
  if (sr.status != PlanStatus::kFound) return r;
  r.cost = sr.cost;
  const auto& motions = internal::Access::primitives(*context_).motions();
  for (const SearchStep& step : sr.steps) {
    const Motion& m = motions[step.motion];
    PlannedMotion pm;
    pm.primitive = m.primitive;
    pm.direction = static_cast<schema::Direction>(m.direction);
    pm.from = step.from;
    pm.to = {step.from.x + m.dx, step.from.y + m.dy, m.end_heading, m.end_alpha};
    pm.cost = m.cost;
    r.motions.push_back(pm);
  }
  if (r.motions.empty()) {
    // Start is the goal: a single-sample path at the lattice state.
    const ContinuousState c = toContinuous(lib.lattice, start);
    PathSample q;
    q.x3 = c.x3;
    q.y3 = c.y3;
    q.theta3 = c.theta3;
    q.beta3 = lib.lattice.beta3e[start.alpha];
    q.beta2 = lib.lattice.beta2e[start.alpha];
    q.alpha = c.alpha_e;
    r.path.push_back(q);
  } else {
    r.path = samplePath(lib, r.motions, options_.path_spacing_m);
  }
  r.clearance_m = pathClearance(lib.vehicle, *st.checker, r.path);
  return r;
}

}  // namespace g2t::runtime
