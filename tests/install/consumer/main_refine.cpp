// consumer_refine LIBRARY.h5 SCENARIO.scenario.yaml: the scenario planned with the installed runtime and
// refined with the installed g2t::refine from its exact start state to its exact goal pose; prints the
// refinement's status, the lattice and refined costs and the goal error.
#include <cstdio>
#include <limits>

#include "g2t/io/map_loader.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/refine/refiner.hpp"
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
    g2t::refine::RefineOptions untimed_refine;  // nor the refinement
    untimed_refine.max_time_s = std::numeric_limits<double>::infinity();
    g2t::refine::Refiner refiner(lib, untimed_refine);
    const g2t::runtime::VehicleState start =
        g2t::runtime::equilibriumState(lib.vehicle.geometry, sc.start.x, sc.start.y, sc.start.heading, sc.start.steering);
    const g2t::runtime::GoalPose goal{sc.goal.x, sc.goal.y, sc.goal.heading, sc.goal.steering};
    const g2t::refine::RefinedPlan p = g2t::refine::planAndRefine(planner, &refiner, grid, start, goal);
    const g2t::refine::RefineResult& f = p.refinement;
    std::printf("status %s refinement %s cost %.2f -> %.2f goal error %.1e m\n", p.status.c_str(), g2t::refine::toString(f.status),
                f.lattice_cost, f.status == g2t::refine::RefineStatus::kRefined ? f.refined_cost : f.lattice_cost, f.goal_error_m);
  } catch (const std::exception& e) {
    std::printf("error: %s\n", e.what());
    return 1;
  }
  return 0;
}
