// The measured runs of the peer benchmark; see peer_runs.hpp.
#include "peer_runs.hpp"

#include "g2t/runtime/planner_access.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <ompl/control/PathControl.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>

namespace ob = ompl::base;
namespace oc = ompl::control;

namespace g2t::bench {
namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

int directionSwitches(const oc::PathControl& path) {
  int sw = 0;
  double last_v = 0.0;
  for (std::size_t k = 0; k < path.getControlCount(); ++k) {
    const double v = path.getControl(k)->as<oc::RealVectorControlSpace::ControlType>()->values[1] >= 0 ? 1.0 : -1.0;
    if (k > 0 && v != last_v) ++sw;
    last_v = v;
  }
  return sw;
}

double trailerArcLength(oc::PathControl path) {
  path.interpolate();
  double len = 0.0;
  for (std::size_t k = 1; k < path.getStateCount(); ++k) {
    const RigPose a = rigPose(path.getState(k - 1)), b = rigPose(path.getState(k));
    len += std::hypot(b.x3 - a.x3, b.y3 - a.y3);
  }
  return len;
}
}  // namespace

OurRow runOurs(runtime::Planner& planner, const io::Scenario& sc, const runtime::OccupancyGrid& grid, int runs) {
  OurRow row;
  row.scenario = sc.name;
  row.reference = sc.reference;
  row.runs = runs;
  const auto t0 = Clock::now();
  planner.prepareMap(grid);
  row.map_precompute_ms = msSince(t0);
  const runtime::ContinuousState start{sc.start.x, sc.start.y, sc.start.heading, sc.start.steering};
  const runtime::ContinuousState goal{sc.goal.x, sc.goal.y, sc.goal.heading, sc.goal.steering};
  std::vector<double> times, heuristic;
  for (int i = 0; i < runs; ++i) {
    runtime::internal::Access::forgetGoalCache(planner);
    const auto t = Clock::now();
    const runtime::PlanResult r = planner.plan(grid, start, goal);
    const double ms = msSince(t);
    row.status = runtime::toString(r.status);
    std::fprintf(stderr, "  ours %s run %d/%d: %s, %.0f ms\n", sc.name.c_str(), i + 1, runs, row.status.c_str(), ms);
    if (r.status != runtime::PlanStatus::kFound) continue;
    ++row.found;
    times.push_back(ms);
    heuristic.push_back(r.heuristic_prepare_s * 1e3);
    row.expanded = static_cast<double>(r.stats.expanded);
    row.edges = static_cast<double>(r.stats.evaluated_edges);
    row.cost = r.cost;
    row.length = r.path.empty() ? 0.0 : r.path.back().s_m;
    int sw = 0;
    for (std::size_t k = 1; k < r.motions.size(); ++k) sw += r.motions[k].direction != r.motions[k - 1].direction;
    row.switches = sw;
  }
  row.time_ms = summarise(times);
  row.heuristic_ms = summarise(heuristic);
  return row;
}

OmplRow runOmpl(oc::SimpleSetup& ss, const std::string& scenario, const std::string& name, int runs, double limit_s,
                const RigOmplOptions& options) {
  OmplRow row;
  row.scenario = scenario;
  row.planner = name;
  row.runs = runs;
  std::vector<double> times, lengths, switches, misses;
  for (int i = 0; i < runs; ++i) {
    ss.clear();
    ss.setPlanner(makePlanner(name, ss.getSpaceInformation(), options));
    ss.setup();
    const auto t = Clock::now();
    const ob::PlannerStatus st = ss.solve(limit_s);
    const double ms = msSince(t);
    std::fprintf(stderr, "  OMPL %s %s run %d/%d: %s, %.0f ms\n", name.c_str(), scenario.c_str(), i + 1, runs,
                 st.asString().c_str(), ms);
    if (st != ob::PlannerStatus::EXACT_SOLUTION) {
      if (st == ob::PlannerStatus::APPROXIMATE_SOLUTION) misses.push_back(ss.getProblemDefinition()->getSolutionDifference());
      continue;
    }
    ++row.solved;
    times.push_back(ms);
    const oc::PathControl& path = ss.getSolutionPath();
    switches.push_back(directionSwitches(path));
    lengths.push_back(trailerArcLength(path));
  }
  row.time_ms = summarise(times);
  row.length_m = summarise(lengths);
  row.switches = summarise(switches);
  row.miss = summarise(misses);
  return row;
}

}  // namespace g2t::bench
