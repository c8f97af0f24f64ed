// consumer_io LIBRARY.h5 SCENARIO.scenario.yaml: the scenario and its ROS map read with the installed
// g2t::io, planned with the installed runtime; prints status, cost and the number of primitives.
#include <cstdio>
#include <limits>

#include "g2t/io/map_loader.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/planner.hpp"

int main(int argc, char** argv) {
  if (argc != 3) return 2;
  try {
    const g2t::schema::Library lib = g2t::runtime::loadLibrary(argv[1]);
    const g2t::io::Scenario sc = g2t::io::loadScenario(argv[2]);
    const g2t::runtime::OccupancyGrid grid = g2t::io::loadMap(sc.map_path);
    g2t::runtime::PlannerOptions untimed;  // the printed plan must not depend on the machine's load
    untimed.limits.max_time_s = std::numeric_limits<double>::infinity();
    g2t::runtime::Planner planner(lib, untimed);
    const g2t::runtime::ContinuousState start{sc.start.x, sc.start.y, sc.start.heading, sc.start.steering};
    const g2t::runtime::ContinuousState goal{sc.goal.x, sc.goal.y, sc.goal.heading, sc.goal.steering};
    const g2t::runtime::PlanResult r = planner.plan(grid, start, goal);
    std::printf("status %s cost %.2f primitives %zu\n", g2t::runtime::toString(r.status), r.cost, r.motions.size());
  } catch (const std::exception& e) {
    std::printf("error: %s\n", e.what());
    return 1;
  }
  return 0;
}
