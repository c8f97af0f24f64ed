// lattice-plan: plans one scenario with one primitive library and writes the plan as JSON and SVG.
//   lattice-plan --library LIB.h5 SCENARIO.scenario.yaml [--json OUT.json] [--svg OUT.svg]
// Prints one summary line. Exit codes (also in --help and README.md): 0 plan found; 1 error (bad input,
// unreadable library, write failure: the message names the file); 2 no plan (the status says why);
// 64 usage error (bad or missing arguments).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "g2t/common/files.hpp"
#include "g2t/io/map_loader.hpp"
#include "g2t/io/plan_output.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/runtime/library_loader.hpp"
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
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lattice-plan: plan a general 2-trailer manoeuvre with a primitive library (A* on an occupancy grid)"};
  app.footer(kExitCodes);
  app.set_version_flag("--version", std::string("lattice-plan (g2t) ") + G2T_VERSION);
  std::string library, scenario_path, json_path, svg_path;
  double max_time_s = 5.0;
  std::size_t max_expansions = 2'000'000;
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
    const g2t::schema::Library lib = g2t::runtime::loadLibrary(library);
    const double load_ms = msSince(t_load);

    g2t::runtime::PlannerOptions opts;
    opts.limits.max_time_s = max_time_s;
    opts.limits.max_expansions = max_expansions;
    g2t::runtime::Planner planner(lib, opts);
    const auto t_fp = Clock::now();
    planner.footprintsFor(grid);  // the per-map precomputation, reported apart from planning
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

    // With --json - (or --svg -) standard output carries the document: the summary goes to stderr.
    std::FILE* summary = json_path == "-" || svg_path == "-" ? stderr : stdout;
    std::fprintf(summary, "%s: status %s, cost %.2f, planning %.2f ms, expanded %zu, edges %zu, primitives %zu, switches %d, "
                "path %.1f m (library load %.0f ms, footprint table %.0f ms)\n",
                sc.name.c_str(), rep.status.c_str(), found ? r.cost : 0.0, plan_ms, r.stats.expanded, r.stats.evaluated_edges,
                r.motions.size(), switches, r.path.empty() ? 0.0 : r.path.back().s_m, load_ms, footprint_ms);
    return found ? 0 : kExitNoPlan;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lattice-plan: error: %s\n", e.what());
    return kExitError;
  }
}
