// lattice-plan: plans one scenario with one primitive library and writes the plan as JSON and SVG.
//   lattice-plan --library LIB.h5 SCENARIO.scenario.yaml [--json OUT.json] [--svg OUT.svg]
// Prints one summary line. Exit codes: 0 plan found, 2 no plan (status says why), 1 bad input.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "g2t/io/map_loader.hpp"
#include "g2t/io/plan_output.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/planner.hpp"

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

g2t::io::PlanEndpoint endpoint(const g2t::schema::LatticeInfo& lat, const g2t::runtime::SnapResult& s,
                               const g2t::io::ScenarioState& given) {
  const g2t::runtime::ContinuousState c = g2t::runtime::toContinuous(lat, s.state);
  return {c.x3, c.y3, c.theta3, c.alpha_e, c.x3 - given.x, c.y3 - given.y, s.offsets.heading_rad};
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lattice-plan: plan a general 2-trailer manoeuvre with a primitive library (A* on an occupancy grid)"};
  std::string library, scenario_path, json_path, svg_path;
  double max_time_s = 5.0;
  std::size_t max_expansions = 2'000'000;
  double margin_m = 0.0;
  app.add_option("--library", library, "primitive library (HDF5) from lattice-factory")->required()->check(CLI::ExistingFile);
  app.add_option("scenario", scenario_path, "scenario file (configs/scenarios/*.scenario.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--json", json_path, "write the plan as JSON (format: schema/plan_format.md)");
  app.add_option("--svg", svg_path, "write a picture of the plan (SVG)");
  app.add_option("--max-time", max_time_s, "search time limit, s")->check(CLI::PositiveNumber);
  app.add_option("--max-expansions", max_expansions, "search expansion limit")->check(CLI::PositiveNumber);
  app.add_option("--margin", margin_m, "safety margin, m: every body rectangle grown by it in the collision check")
      ->check(CLI::Range(0.0, 10.0));
  CLI11_PARSE(app, argc, argv);

  try {
    const g2t::io::Scenario sc = g2t::io::loadScenario(scenario_path);
    const g2t::runtime::OccupancyGrid grid = g2t::io::loadMap(sc.map_path);
    const auto t_load = Clock::now();
    const g2t::schema::Library lib = g2t::runtime::loadLibrary(library);
    const double load_ms = msSince(t_load);

    g2t::runtime::PlannerOptions opts;
    opts.limits.max_time_s = max_time_s;
    opts.limits.max_expansions = max_expansions;
    opts.footprint.margin_m = margin_m;
    g2t::runtime::Planner planner(lib, opts);
    const auto t_fp = Clock::now();
    planner.prepareMap(grid);  // the per-map precomputation, reported apart from planning
    const double footprint_ms = msSince(t_fp);
    const auto t_plan = Clock::now();
    const g2t::runtime::ContinuousState start{sc.start.x, sc.start.y, sc.start.heading, sc.start.steering};
    const g2t::runtime::ContinuousState goal{sc.goal.x, sc.goal.y, sc.goal.heading, sc.goal.steering};
    const g2t::runtime::PlanResult r = planner.plan(grid, start, goal);
    const double plan_ms = msSince(t_plan);
    const bool found = r.status == g2t::runtime::PlanStatus::kFound;

    g2t::io::PlanReport rep;
    rep.status = g2t::runtime::toString(r.status);
    rep.cost = found ? r.cost : std::nan("");
    rep.planning_time_ms = plan_ms;
    rep.expanded_states = static_cast<std::int64_t>(r.stats.expanded);
    rep.evaluated_edges = static_cast<std::int64_t>(r.stats.evaluated_edges);
    rep.margin_m = margin_m;
    rep.clearance_m = found ? r.clearance_m : std::nan("");
    rep.start = endpoint(lib.lattice, r.start, sc.start);
    rep.goal = endpoint(lib.lattice, r.goal, sc.goal);
    int switches = 0;
    for (std::size_t i = 0; i < r.motions.size(); ++i) {
      rep.primitives.push_back({r.motions[i].primitive, static_cast<int>(r.motions[i].direction)});
      if (i > 0 && r.motions[i].direction != r.motions[i - 1].direction) ++switches;
    }
    for (const auto& s : r.path) rep.path.push_back({s.x3, s.y3, s.theta3, s.beta3, s.beta2, s.alpha, s.direction, s.s_m});
    rep.scenario = sc.name;
    rep.library = std::filesystem::path(library).filename().string();
    if (!json_path.empty()) g2t::io::writePlanJson(rep, json_path);
    if (!svg_path.empty()) g2t::io::writePlanSvg(rep, grid, lib.vehicle, svg_path);

    std::printf("%s: status %s, cost %.2f, planning %.2f ms, expanded %zu, edges %zu, primitives %zu, switches %d, "
                "path %.1f m, clearance %.2f m (library load %.0f ms, map preparation %.0f ms)\n",
                sc.name.c_str(), rep.status.c_str(), found ? r.cost : 0.0, plan_ms, r.stats.expanded, r.stats.evaluated_edges,
                r.motions.size(), switches, r.path.empty() ? 0.0 : r.path.back().s_m, found ? r.clearance_m : 0.0, load_ms, footprint_ms);
    return found ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lattice-plan: error: %s\n", e.what());
    return 1;
  }
}
