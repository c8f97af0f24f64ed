// lattice-plan: plans one scenario with one primitive library and writes the plan as JSON and SVG.
//   lattice-plan --library LIB.h5 SCENARIO.scenario.yaml [--json OUT.json] [--svg OUT.svg] [--no-refine] [--refine-max-time S] [--margin M]
// By default the lattice plan is refined (g2t::refine) to start exactly at the scenario's start state and
// end exactly at its goal; --no-refine gives the lattice plan between the nearest lattice states.
// Prints one summary line. Exit codes (also in --help and README.md): 0 plan found; 1 error (bad input,
// unreadable library, write failure: the message names the file); 2 no plan (the status says why);
// 64 usage error (bad or missing arguments).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "g2t/common/files.hpp"
#include "g2t/io/map_loader.hpp"
#include "g2t/io/plan_output.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "g2t/model/equilibrium.hpp"
#include "g2t/refine/refiner.hpp"
#include "g2t/runtime/planner.hpp"

namespace {
constexpr int kExitError = 1, kExitNoPlan = 2, kExitUsage = 64;
constexpr const char* kExitCodes =
    "Exit codes: 0 plan found; 1 error (bad input, unreadable library, write failure); 2 no plan (the status "
    "says why: no_path, limit_reached, invalid_start, invalid_goal, ...); 64 usage error.";

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

g2t::io::PlanEndpoint endpoint(const g2t::schema::LatticeInfo& lat, const g2t::runtime::SnapResult& s,
                               const g2t::io::ScenarioState& given) {
  const g2t::runtime::ContinuousState c = g2t::runtime::toContinuous(lat, s.state);
  return {c.x3, c.y3, c.theta3, c.alpha_e, c.x3 - given.x, c.y3 - given.y, s.offsets.heading_rad};
}

/// The scenario's start as a full vehicle state: beta3, beta2 as given, else the equilibrium of the
/// steering. Empty `problem` when valid; nothing is clamped.
g2t::runtime::VehicleState startState(const g2t::io::ScenarioState& s, const g2t::model::VehicleParams& v, std::string* problem) {
  g2t::runtime::VehicleState x{s.x, s.y, s.heading, 0.0, 0.0, s.steering, 0.0};
  if (std::string p = g2t::runtime::startStateProblem(x, v); !p.empty()) {  // bounds first, before any equilibrium
    *problem = p;
    return x;
  }
  if (s.beta3 && s.beta2) {
    x.beta3 = *s.beta3;
    x.beta2 = *s.beta2;
  } else {
    try {
      const g2t::model::Equilibrium e = g2t::model::equilibrium(v.geometry, s.steering);
      x.beta3 = s.beta3.value_or(e.beta3e);
      x.beta2 = s.beta2.value_or(e.beta2e);
    } catch (const std::domain_error& e) {
      *problem = std::string("start steering: ") + e.what() + "; give beta3 and beta2 for a start that is not in equilibrium";
      return x;
    }
  }
  *problem = g2t::runtime::startStateProblem(x, v);
  return x;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lattice-plan: plan a general 2-trailer manoeuvre with a primitive library (A* on an occupancy grid)"};
  app.footer(kExitCodes);
  app.set_version_flag("--version", std::string("lattice-plan (g2t) ") + G2T_VERSION);
  std::string library, scenario_path, json_path, svg_path;
  double max_time_s = 5.0;
  std::size_t max_expansions = 2'000'000;
  double margin_m = 0.0;
  const auto finite_positive = CLI::Validator(
      [](std::string& v) {
        double d = 0.0;
        try {
          std::size_t used = 0;
          d = std::stod(v, &used);
          if (used != v.size()) return std::string("not a number: ") + v;
        } catch (const std::exception&) {
          return std::string("not a number: ") + v;
        }
        return std::isfinite(d) && d > 0.0 ? std::string() : std::string("must be a finite positive number, got ") + v;
      },
      "POSITIVE");
  app.add_option("--library", library, "primitive library (HDF5) from lattice-factory")->required()->check(CLI::ExistingFile);
  app.add_option("scenario", scenario_path, "scenario file (configs/scenarios/*.scenario.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--json", json_path, "write the plan as JSON (format: schema/plan_format.md); - = standard output");
  app.add_option("--svg", svg_path, "write a picture of the plan (SVG); - = standard output");
  app.add_option("--max-time", max_time_s, "search time limit, s")->check(finite_positive);
  app.add_option("--max-expansions", max_expansions, "search expansion limit (1 .. 10^12)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1'000'000'000'000}));
  double refine_max_time_s = g2t::refine::RefineOptions{}.max_time_s;
  app.add_option("--refine-max-time", refine_max_time_s,
                 "refinement time budget, s (all lattice candidates together); when it runs out the lattice plan is kept")
      ->check(finite_positive);
  bool no_refine = false;
  app.add_flag("--no-refine", no_refine, "lattice plan only: no optimal-control refinement (start and goal snapped to the lattice)");
  app.add_option("--margin", margin_m, "safety margin, m: every body rectangle grown by it in the collision check")
      ->check(CLI::Range(0.0, 10.0));
  try {
    app.parse(argc, argv);
    // Outputs are checked before any work: an empty name or two outputs into one file lose a result.
    for (const auto* o : {"--json", "--svg"}) {
      if (app.count(o) && (o[2] == 'j' ? json_path : svg_path).empty()) throw CLI::ValidationError(o, "the output path is empty");
    }
    if (!json_path.empty() && !svg_path.empty() && g2t::common::sameOutput(json_path, svg_path)) {
      throw CLI::ValidationError("--json/--svg", "both write to " + json_path + ": give two different files");
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitUsage;
  }

  try {
    const g2t::io::Scenario sc = g2t::io::loadScenario(scenario_path);
    const g2t::runtime::OccupancyGrid grid = g2t::io::loadMap(sc.map_path);
    const auto t_load = Clock::now();
    // Samples on demand and the heuristic table in place: the plan reads only its own primitives'
    // trajectories and the table's pages its search looks up (runtime/README.md).
    g2t::runtime::LoadOptions load;
    load.samples_on_demand = true;
    load.heuristic_in_place = true;
    const g2t::schema::Library lib = g2t::runtime::loadLibrary(library, {}, load);
    const double load_ms = msSince(t_load);

    g2t::runtime::PlannerOptions opts;
    opts.limits.max_time_s = max_time_s;
    opts.limits.max_expansions = max_expansions;
    opts.footprint.margin_m = margin_m;
    const auto t_ctx = Clock::now();
    g2t::runtime::Planner planner(lib, opts);
    const double context_ms = msSince(t_ctx);
    const auto t_fp = Clock::now();
    planner.prepareMap(grid);  // the per-map precomputation, reported apart from planning
    const double footprint_ms = msSince(t_fp);
    const auto t_plan = Clock::now();
    std::string start_problem;
    const g2t::runtime::VehicleState start = startState(sc.start, lib.vehicle, &start_problem);
    const g2t::runtime::GoalPose goal{sc.goal.x, sc.goal.y, sc.goal.heading, sc.goal.steering};
    std::unique_ptr<g2t::refine::Refiner> refiner;  // not constructed for --no-refine
    if (!no_refine) {
      g2t::refine::RefineOptions ro;
      ro.max_time_s = refine_max_time_s;
      refiner = std::make_unique<g2t::refine::Refiner>(lib, ro);
    }
    g2t::refine::RefinedPlan p;
    if (!start_problem.empty()) {
      p.status = "invalid_start";
      p.reason = start_problem;
    } else {
      p = g2t::refine::planAndRefine(planner, refiner.get(), grid, start, goal);
    }
    const double plan_ms = msSince(t_plan);
    const g2t::runtime::PlanResult& r = p.lattice;
    const bool found = p.status == "found";
    const bool refined = p.refinement.status == g2t::refine::RefineStatus::kRefined;

    g2t::io::PlanReport rep;
    rep.status = p.status;
    rep.reason = p.reason;
    rep.cost = found ? (refined ? p.refinement.refined_cost : r.cost) : std::nan("");
    rep.planning_time_ms = plan_ms;
    rep.expanded_states = static_cast<std::int64_t>(r.stats.expanded);
    rep.evaluated_edges = static_cast<std::int64_t>(r.stats.evaluated_edges);
    rep.margin_m = margin_m;
    rep.clearance_m = found ? r.clearance_m : std::nan("");
    rep.start = endpoint(lib.lattice, r.start, sc.start);
    rep.goal = endpoint(lib.lattice, r.goal, sc.goal);
    if (refined) {  // the refined path starts and ends exactly where asked
      rep.start = {sc.start.x, sc.start.y, sc.start.heading, sc.start.steering, 0.0, 0.0, 0.0};
      rep.goal = {sc.goal.x, sc.goal.y, sc.goal.heading, sc.goal.steering, 0.0, 0.0, 0.0};
    }
    if (start_problem.empty())
      rep.start_state = g2t::io::PlanVehicleState{start.x3, start.y3, start.theta3, start.beta3, start.beta2, start.alpha, start.omega};
    if (found) {
      const g2t::refine::RefineResult& f = p.refinement;
      rep.refinement = g2t::io::PlanRefinement{no_refine ? "off" : g2t::refine::toString(f.status),
                                               f.reason, f.iterations, f.time_ms, r.cost, f.refined_cost, f.max_violation,
                                               f.start_error_m, f.start_error_rad, f.goal_error_m, f.goal_error_rad};
      if (no_refine) rep.refinement->lattice_cost = r.cost;
    }
    int switches = 0;
    for (std::size_t i = 0; i < r.motions.size(); ++i) {
      rep.primitives.push_back({r.motions[i].primitive, static_cast<int>(r.motions[i].direction)});
      if (i > 0 && r.motions[i].direction != r.motions[i - 1].direction) ++switches;
    }
    auto toSamples = [](const std::vector<g2t::runtime::PathSample>& path) {
      std::vector<g2t::io::PlanSample> out;
      for (const auto& s : path) out.push_back({s.x3, s.y3, s.theta3, s.beta3, s.beta2, s.alpha, s.direction, s.s_m});
      return out;
    };
    rep.path = toSamples(p.path());
    if (refined) rep.lattice_path = toSamples(r.path);
    rep.scenario = sc.name;
    rep.library = std::filesystem::path(library).filename().string();
    if (!json_path.empty()) g2t::io::writePlanJson(rep, json_path);
    if (!svg_path.empty()) g2t::io::writePlanSvg(rep, grid, lib.vehicle, svg_path);

    const double path_m = rep.path.empty() ? 0.0 : rep.path.back().s;
    // With --json - (or --svg -) standard output carries the document: the summary goes to stderr.
    std::FILE* summary = json_path == "-" || svg_path == "-" ? stderr : stdout;
    std::fprintf(summary, "%s: status %s, cost %.2f, planning %.2f ms, expanded %zu, edges %zu, primitives %zu, switches %d, "
                 "path %.1f m, lattice clearance %.2f m (library load %.0f ms, context %.0f ms with %s tables, map "
                 "preparation %.0f ms)\n",
                 sc.name.c_str(), rep.status.c_str(), found ? rep.cost : 0.0, plan_ms, r.stats.expanded, r.stats.evaluated_edges,
                 r.motions.size(), switches, path_m, found ? r.clearance_m : 0.0, load_ms, context_ms,
                 planner.context().footprintsStored() && planner.context().boundsStored() ? "stored" : "built", footprint_ms);
    if (!p.reason.empty()) std::fprintf(summary, "  reason: %s\n", p.reason.c_str());
    if (rep.refinement) {
      const g2t::io::PlanRefinement& f = *rep.refinement;
      std::fprintf(summary, "  refinement %s: %d iterations, %.1f ms, cost %.2f -> %.2f, goal error %.1e m / %.1e rad%s%s\n",
                   f.status.c_str(), f.iterations, f.time_ms, f.lattice_cost, refined ? f.refined_cost : f.lattice_cost,
                   f.goal_error_m, f.goal_error_rad, f.reason.empty() ? "" : ": ", f.reason.c_str());
    }
    return found ? 0 : kExitNoPlan;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lattice-plan: error: %s\n", e.what());
    return kExitError;
  }
}
