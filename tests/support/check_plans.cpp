// g2t-check-plans: plans scenarios with a library and judges every plan with the independent checker
// (plan_check.hpp: re-simulation of eq. (1), bounds of eq. (4), exact footprint against the map).
//   g2t-check-plans --library LIB.h5 A.scenario.yaml [B.scenario.yaml ...]
// Prints a Markdown table, one row per scenario. Exit codes: 0 every plan found and passed, 3 a plan
// failed the check or none was found, 1 bad input. No planning time limit (the expansion limit stays).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "g2t/io/map_loader.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/planner.hpp"
#include "plan_check.hpp"
#include "plan_from_result.hpp"

using namespace g2t;

int main(int argc, char** argv) {
  CLI::App app{"g2t-check-plans: plan scenarios and check each plan independently (re-simulation, bounds, footprint)"};
  std::string library;
  std::vector<std::string> scenarios;
  app.add_option("--library", library, "primitive library (HDF5)")->required()->check(CLI::ExistingFile);
  app.add_option("scenarios", scenarios, "scenario files")->required()->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  try {
    const schema::Library lib = runtime::loadLibrary(library);
    runtime::PlannerOptions opts;
    opts.limits.max_time_s = 1e9;
    runtime::Planner planner(lib, opts);
    std::printf("| scenario | status | primitives | cost m | check | worst sample err m / rad | worst joint err m / rad "
                "| path err m / rad / steering rad | footprint poses |\n|---|---|---|---|---|---|---|---|---|\n");
    bool all_ok = true;
    for (const std::string& path : scenarios) {
      const io::Scenario sc = io::loadScenario(path);
      const runtime::OccupancyGrid grid = io::loadMap(sc.map_path);
      const runtime::PlanResult r =
          planner.plan(grid, runtime::ContinuousState{sc.start.x, sc.start.y, sc.start.heading, sc.start.steering},
                       runtime::ContinuousState{sc.goal.x, sc.goal.y, sc.goal.heading, sc.goal.steering});
      if (r.status != runtime::PlanStatus::kFound) {
        std::printf("| %s | %s | | | not checked | | | | |\n", sc.name.c_str(), runtime::toString(r.status));
        all_ok = false;
        continue;
      }
      const test_support::PlanUnderTest p = test_support::planFromResult(lib.lattice, r);
      const test_support::CheckGrid cg{grid.width(), grid.height(), grid.resolution(), grid.originX(), grid.originY(),
                                       grid.cells()};
      const test_support::PlanCheckReport rep = test_support::checkPlan(lib, cg, p);
      all_ok = all_ok && rep.ok();
      std::printf("| %s | %s | %zu | %.2f | %s | %.2g / %.2g | %.2g / %.2g | %.2g / %.2g / %.2g | %zu |\n", sc.name.c_str(),
                  runtime::toString(r.status), r.motions.size(), r.cost, rep.ok() ? "ok" : "FAILED",
                  rep.max_sample_position_error_m, rep.max_sample_angle_error_rad, rep.max_joint_position_error_m,
                  rep.max_joint_angle_error_rad, rep.max_path_position_error_m, rep.max_path_angle_error_rad,
                  rep.max_path_steering_error_rad, rep.footprint_poses);
      if (!rep.ok()) std::fprintf(stderr, "%s: %s\n", sc.name.c_str(), rep.summary().c_str());
    }
    return all_ok ? 0 : 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "g2t-check-plans: error: %s\n", e.what());
    return 1;
  }
}
