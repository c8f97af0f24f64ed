#include "g2t/runtime/planner.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "g2t/runtime/lookup_heuristic.hpp"
#include "weighted_heuristic.hpp"

namespace g2t::runtime {

namespace {
std::unique_ptr<Heuristic> makeHeuristic(const schema::Library& lib, bool use_table) {
  if (use_table && lib.heuristic) return std::make_unique<LookupTableHeuristic>(lib);
  return std::make_unique<EuclideanHeuristic>(lib);
}
std::unique_ptr<Heuristic> makeWeighted(const Heuristic& h, double w) {
  if (!(std::isfinite(w) && w >= 1.0)) {
    throw std::invalid_argument("planner: suboptimality_bound = " + std::to_string(w) + " must be finite and >= 1");
  }
  if (w == 1.0) return nullptr;
  return std::make_unique<detail::WeightedHeuristic>(h, w);
}
}  // namespace

Planner::Planner(const schema::Library& lib, const PlannerOptions& options)
    : lib_(&lib),
      options_(options),
      set_(lib, options.validation),
      base_heuristic_(makeHeuristic(lib, options.use_lookup_table)),
      heuristic_(std::make_unique<InformedHeuristic>(set_, *base_heuristic_, options.informed)),
      weighted_(makeWeighted(*heuristic_, options.suboptimality_bound)),
      search_(set_, weighted_ ? *weighted_ : static_cast<const Heuristic&>(*heuristic_), options.limits) {
  search_.setLazy(options.lazy_edges);
  if (!(std::isfinite(options.path_spacing_m) && options.path_spacing_m > 0.0)) {
    throw std::invalid_argument("planner: path_spacing_m = " + std::to_string(options.path_spacing_m) +
                                " must be positive");
  }
}

const SweptFootprints& Planner::footprintsFor(const OccupancyGrid& grid) {
  checkerFor(grid);
  return *footprints_;
}

const SweptFootprints& Planner::tableFor(const OccupancyGrid& grid) {
  last_build_s_ = 0.0;
  if (!footprints_ || !footprints_->compatibleWith(grid)) {
    const auto t0 = std::chrono::steady_clock::now();
    checker_.reset();
    footprints_.reset();
    footprints_ = std::make_unique<SweptFootprints>(set_, grid, options_.footprint);
    last_build_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return *footprints_;
}

const CollisionChecker& Planner::checkerFor(const OccupancyGrid& grid) {
  const SweptFootprints& fp = tableFor(grid);
  last_map_s_ = 0.0;
  const uint64_t hash = grid.contentHash();
  if (!checker_ || checker_grid_ != &grid || checker_cells_ != grid.cells().data() || checker_hash_ != hash) {
    const auto t0 = std::chrono::steady_clock::now();
    checker_.reset();
    checker_ = std::make_unique<CollisionChecker>(fp, grid);
    checker_grid_ = &grid;
    checker_cells_ = grid.cells().data();
    checker_hash_ = hash;
    heuristic_->prepareMap(grid, checker_.get());
    last_map_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return *checker_;
}

PlanResult Planner::plan(const OccupancyGrid& grid, const ContinuousState& start, const ContinuousState& goal) {
  const SnapResult s = snapToLattice(lib_->lattice, start);
  const SnapResult g = snapToLattice(lib_->lattice, goal);
  PlanResult r = plan(grid, s.state, g.state);
  r.start = s;
  r.goal = g;
  return r;
}

PlanResult Planner::plan(const OccupancyGrid& grid, const LatticeState& start, const LatticeState& goal) {
  PlanResult r;
  r.suboptimality_bound = options_.suboptimality_bound;
  r.start.state = start;
  r.goal.state = goal;
  const CollisionChecker& checker = checkerFor(grid);
  r.footprint_build_s = last_build_s_;
  r.map_prepare_s = last_map_s_;
  const auto t0 = std::chrono::steady_clock::now();
  heuristic_->prepare(grid, goal, &checker);
  r.heuristic_prepare_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  SearchResult sr = search_.search(checker, start, goal);
  r.status = sr.status;
  r.stats = sr.stats;
  if (sr.status != PlanStatus::kFound) return r;
  r.cost = sr.cost;
  const auto& motions = set_.motions();
  for (const SearchStep& st : sr.steps) {
    const Motion& m = motions[st.motion];
    PlannedMotion pm;
    pm.primitive = m.primitive;
    pm.direction = static_cast<schema::Direction>(m.direction);
    pm.from = st.from;
    pm.to = {st.from.x + m.dx, st.from.y + m.dy, m.end_heading, m.end_alpha};
    pm.cost = m.cost;
    r.motions.push_back(pm);
  }
  if (r.motions.empty()) {
    // Start is the goal: a single-sample path at the lattice state.
    const ContinuousState c = toContinuous(lib_->lattice, start);
    PathSample q;
    q.x3 = c.x3;
    q.y3 = c.y3;
    q.theta3 = c.theta3;
    q.beta3 = lib_->lattice.beta3e[start.alpha];
    q.beta2 = lib_->lattice.beta2e[start.alpha];
    q.alpha = c.alpha_e;
    r.path.push_back(q);
  } else {
    r.path = samplePath(*lib_, r.motions, options_.path_spacing_m);
  }
  return r;
}

}  // namespace g2t::runtime
