// consumer LIBRARY.h5 X0 Y0 X1 Y1: loads the library with the installed runtime, plans from (X0, Y0) to
// (X1, Y1) (m, heading 0, straight steering) on an empty 40 m x 40 m map of 0.1 m cells whose origin is
// off the lattice, on two threads sharing one PlanningContext, and prints each thread's status and cost.
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <thread>

#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/planner.hpp"

int main(int argc, char** argv) {
  if (argc != 6) return 2;
  try {
    const g2t::schema::Library lib = g2t::runtime::loadLibrary(argv[1]);
    const g2t::runtime::PlanningContext context(lib);
    const g2t::runtime::OccupancyGrid grid(400, 400, 0.1, 0.05, -0.03, std::vector<uint8_t>(400 * 400, 0));
    const g2t::runtime::ContinuousState start{std::atof(argv[2]), std::atof(argv[3]), 0.0, 0.0};
    const g2t::runtime::ContinuousState goal{std::atof(argv[4]), std::atof(argv[5]), 0.0, 0.0};
    g2t::runtime::SearchOptions untimed;  // the printed plans must not depend on the machine's load
    untimed.limits.max_time_s = std::numeric_limits<double>::infinity();
    g2t::runtime::PlanResult results[2];
    std::thread other([&] { results[1] = g2t::runtime::Planner(context, untimed).plan(grid, start, goal); });
    results[0] = g2t::runtime::Planner(context, untimed).plan(grid, start, goal);
    other.join();
    for (const auto& r : results) std::printf("status %s cost %.6f\n", g2t::runtime::toString(r.status), r.cost);
  } catch (const std::exception& e) {
    std::printf("error: %s\n", e.what());
    return 1;
  }
  return 0;
}
