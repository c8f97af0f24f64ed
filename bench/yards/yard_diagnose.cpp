// yard_diagnose: why one yard instance needs many expansions (issue 15). For the instance NAME
// ("<class>_<seed>", as bench_yards names them) it plans with the default planner (optimal A*), then
//   1. along the optimal plan, prints per state the true cost-to-go beside each admissible bound the
//      heuristic takes the max of: the look-up table (free-space optimum inside its window), the map-free
//      bounds outside it (Euclid, heading, directional, lateral; InformedBounds::estimate), the obstacle
//      field on the eroded map, and the heading-aware obstacle bound if the staged search built it;
//   2. re-runs the same A* with a counting wrapper around the planner's heuristic and prints, per 10 m of
//      distance to the goal, how many heuristic evaluations the search made there and which bound was the
//      largest (the one that held those states' f) - where the search spends its effort and which bound
//      is weak there.
// --backward N: also the goal's backward-reachable set on the real lattice (runtime/src/backward_reach.hpp)
// up to N states: sealed (a no_path proof), reached (the start is in it) or budget, states and CPU time.
// Usage: yard_diagnose NAME [--library F] [--max-exp N] [--heading-nodes N] [--backward N]
// Exit status: 0 done (whatever the plan's status), 2 bad arguments or input.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/lookup_heuristic.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/planner_access.hpp"
#include "backward_reach.hpp"
#include "heading_obstacle_bound.hpp"
#include "yard_generator.hpp"

using namespace g2t;
using runtime::InformedHeuristic;
using runtime::LatticeState;

namespace {

[[noreturn]] void usage(const std::string& msg) {
  std::cerr << "yard_diagnose: " << msg << "\n"
            << "usage: yard_diagnose NAME [--library F] [--max-exp N] [--heading-nodes N] [--backward N]\n"
               "  NAME: <class>_<seed> as bench_yards prints it, e.g. rect10_123456\n";
  std::exit(2);
}

// The bounds the heuristic takes the max of, evaluated apart.
struct Parts {
  double table = 0, free = 0, field = 0, heading_obstacle = 0, total = 0;
};
enum Winner { kTable, kFree, kField, kHeadingObstacle, kWinners };
const char* const kWinnerNames[kWinners] = {"table", "free-space", "field", "heading-obst"};  // columns of part 2

struct Probe {
  const InformedHeuristic* h;
  const runtime::LookupTableHeuristic* table;  // null without a library table
  int arrival;
  Parts at(const LatticeState& s, int last, const LatticeState& goal) const {
    Parts p;
    p.table = table ? table->tableValue(s, goal) : std::numeric_limits<double>::infinity();
    if (!std::isfinite(p.table)) p.table = 0.0;  // outside the window: no table value
    p.free = h->bounds().estimate(s, last, goal, arrival == 3 ? 0 : arrival);
    p.field = h->field().valid() ? h->field().lowerBound(s.x, s.y) : 0.0;
    p.heading_obstacle = h->headingBound() ? h->headingBound()->lowerBound(s, last) : 0.0;
    p.total = h->estimateAfter(s, last, goal);
    return p;
  }
  /// The largest part; "table" when the map-free part is the table's exact value (inside its window), else
  /// "free-space" (Euclid, heading, directional, lateral outside it).
  static Winner winner(const Parts& p) {
    Winner w = p.table > 0.0 && p.free <= p.table ? kTable : kFree;
    double best = p.free;
    if (p.field > best) best = p.field, w = kField;
    if (p.heading_obstacle > best) w = kHeadingObstacle;
    return w;
  }
};

/// Forwards to the planner's heuristic and counts, per 10 m of distance to the goal, the evaluations and
/// the largest bound.
class CountingHeuristic final : public runtime::Heuristic {
 public:
  CountingHeuristic(const Probe& probe, double res) : probe_(probe), res_(res) {}
  double estimate(const LatticeState& from, const LatticeState& goal) const override { return estimateAfter(from, 0, goal); }
  double estimateAfter(const LatticeState& from, int last, const LatticeState& goal) const override {
    const Parts p = probe_.at(from, last, goal);
    const int bucket = static_cast<int>(res_ * std::hypot(double(from.x - goal.x), double(from.y - goal.y)) / 10.0);
    auto& row = counts_[bucket];
    row.resize(kWinners + 1, 0);
    ++row[kWinners];
    if (std::isfinite(p.total)) ++row[Probe::winner(p)];
    return p.total;
  }
  const std::map<int, std::vector<long>>& counts() const { return counts_; }

 private:
  Probe probe_;
  double res_;
  mutable std::map<int, std::vector<long>> counts_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) usage("NAME missing");
  const std::string name = argv[1];
  std::string library = "/work/libs/paper.h5";
  if (const char* e = std::getenv("G2T_LIBRARY"); e && *e) library = e;
  double backward = 0;
  double max_exp = 200000, heading_nodes = static_cast<double>(runtime::InformedHeuristicOptions{}.heading_obstacle_nodes);
  for (int i = 2; i < argc; ++i) {
    const std::string f = argv[i];
    if (i + 1 >= argc) usage(f + " needs a value");
    const std::string v = argv[++i];
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    if (f == "--library") library = v;
    else if (f == "--max-exp" && !v.empty() && !*end && d >= 1 && d == std::floor(d) && d <= 1e12) max_exp = d;
    else if (f == "--backward" && !v.empty() && !*end && d >= 1 && d == std::floor(d) && d <= 1e12) backward = d;
    else if (f == "--heading-nodes" && !v.empty() && !*end && d >= 0 && d == std::floor(d) && d <= 1e12) heading_nodes = d;
    else usage("bad argument " + f + " " + v + " (--library a file; --max-exp an integer >= 1, --heading-nodes >= 0)");
  }
  const std::size_t us = name.rfind('_');
  if (us == std::string::npos || us + 1 >= name.size()) usage(name + ": expected <class>_<seed>");
  yards::YardClass cls;
  uint64_t seed = 0;
  try {
    cls = yards::parseYardClass(name.substr(0, us));
  } catch (const std::exception& e) {
    usage(name + ": " + e.what());
  }
  const std::string digits = name.substr(us + 1);
  if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 20) {
    usage(name + ": the seed '" + digits + "' is not an unsigned decimal integer");
  }
  try {
    seed = std::stoull(digits);
  } catch (const std::exception&) {
    usage(name + ": the seed '" + digits + "' does not fit 64 bits");
  }

  const schema::Library lib = runtime::loadLibrary(library);
  runtime::PlannerOptions opt;
  opt.limits.max_time_s = 1e9;  // expansions decide, not the load
  opt.limits.max_expansions = static_cast<std::size_t>(max_exp);
  opt.informed.heading_obstacle_nodes = static_cast<std::size_t>(heading_nodes);
  runtime::Planner planner(lib, opt);
  const yards::YardGenerator gen(runtime::internal::Access::primitives(planner),
                                 runtime::internal::Access::footprints(planner.context()));
  const yards::YardInstance y = gen.make(cls, seed);
  const runtime::PlanResult r = planner.plan(y.grid, y.start, y.goal);
  const LatticeState start = r.start.state, goal = r.goal.state;
  const double res = lib.lattice.resolution_m;
  std::printf("%s: %s, cost %.2f m, %zu expansions, %.1f ms; start (%.1f, %.1f) h%d a%d, goal (%.1f, %.1f) h%d a%d, "
              "distance %.1f m\n",
              name.c_str(), runtime::toString(r.status), r.cost, r.stats.expanded, r.stats.time_s * 1e3, start.x * res,
              start.y * res, start.heading, start.alpha, goal.x * res, goal.y * res, goal.heading, goal.alpha,
              res * std::hypot(double(goal.x - start.x), double(goal.y - start.y)));

  const auto& h = dynamic_cast<const InformedHeuristic&>(runtime::internal::Access::heuristic(planner));
  const runtime::CollisionChecker& checker = runtime::internal::Access::checkerFor(planner, y.grid);
  if (backward > 0) {
    const std::clock_t c0 = std::clock();
    std::size_t found = 0;
    const runtime::detail::BackwardReach br = runtime::detail::backwardReach(
        runtime::internal::Access::primitives(planner), checker, start, goal, static_cast<std::size_t>(backward),
        std::chrono::steady_clock::time_point::max(), &found);
    const char* names[] = {"sealed", "reached", "budget"};
    std::printf("backward reach (at most %.0f states): %s, %zu states, %.1f ms cpu\n", backward,
                names[static_cast<int>(br)], found, 1e3 * double(std::clock() - c0) / CLOCKS_PER_SEC);
  }
  std::unique_ptr<runtime::LookupTableHeuristic> table;
  if (lib.heuristic) table = std::make_unique<runtime::LookupTableHeuristic>(lib);
  const Probe probe{&h, table.get(), h.bounds().goalArrival(checker, goal)};
  std::printf("goal arrival restriction: %d (0 any, 1 forward only, 2 backward only, 3 none)\n", probe.arrival);
  if (h.headingBound()) {
    std::printf("heading-aware obstacle bound built: %zu nodes settled, %.1f MB\n", h.headingBound()->settled(),
                h.headingBound()->memoryBytes() / 1e6);
  }
  std::printf("per-(map, goal) heuristic memory %.1f MB, planner %.1f MB\n", h.memoryBytes() / 1e6,
              planner.memoryBytes() / 1e6);

  if (r.status == runtime::PlanStatus::kFound) {
    // Cost-to-go along the plan: the suffix sums of motion costs and switch costs.
    const double sw = lib.cost.direction_switch_cost;
    std::vector<double> g(r.motions.size() + 1, 0.0);
    for (std::size_t k = 0; k < r.motions.size(); ++k) {
      const bool switched = k > 0 && r.motions[k].direction != r.motions[k - 1].direction;
      g[k + 1] = g[k] + r.motions[k].cost + (switched ? sw : 0.0);
    }
    std::printf("plan: %zu motions, sum %.2f m (search cost %.2f m)\n", r.motions.size(), g.back(), r.cost);
    std::printf("%4s %4s %7s %7s %7s | %7s %7s %7s %7s %7s  %s\n", "step", "dir", "x m", "y m", "to goal", "ctg",
                "h", "table", "free", "field", "hobst  h/ctg");
    for (std::size_t k = 0; k <= r.motions.size(); ++k) {
      const LatticeState s = k < r.motions.size() ? r.motions[k].from : goal;
      const int last = k == 0 ? 0 : (r.motions[k - 1].direction == schema::Direction::kForward ? 1 : 2);
      const Parts p = probe.at(s, last, goal);
      const double ctg = g.back() - g[k];
      std::printf("%4zu %4s %7.1f %7.1f %7.1f | %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f  %.2f\n", k,
                  k < r.motions.size() ? (r.motions[k].direction == schema::Direction::kForward ? "fwd" : "bwd") : "-",
                  s.x * res, s.y * res, res * std::hypot(double(s.x - goal.x), double(s.y - goal.y)), ctg, p.total,
                  p.table, p.free, p.field, p.heading_obstacle, ctg > 0 ? p.total / ctg : 1.0);
    }
  }

  // The same search again, counting where the heuristic is evaluated and which bound is the largest there.
  CountingHeuristic counting(probe, res);
  runtime::SearchLimits limits = opt.limits;
  runtime::AStarSearch search(runtime::internal::Access::primitives(planner), counting, limits);
  const runtime::SearchResult sr = search.search(checker, start, goal);
  std::printf("re-run with the same heuristic (bound as built above, no staging): %s, %zu expansions\n",
              runtime::toString(sr.status), sr.stats.expanded);
  std::printf("%12s %10s", "to goal m", "evals");
  for (const char* w : kWinnerNames) std::printf(" %12s", w);
  std::printf("\n");
  for (const auto& [bucket, row] : counting.counts()) {
    std::printf("%5d-%-6d %10ld", bucket * 10, bucket * 10 + 10, row[kWinners]);
    for (int w = 0; w < kWinners; ++w) std::printf(" %12ld", row[w]);
    std::printf("\n");
  }
  return 0;
}
