// peer_benchmark: our lattice planner and OMPL's control-based planners (SST, KPIECE1, RRT) on the paper's
// three scenarios (configs/scenarios), same vehicle model (eq. 1), same footprint, side by side in one
// process, so that the ratios are measured on the same (shared, noisy) machine at the same time.
//
//   peer_benchmark --library PATH [--out-dir DIR]      writes DIR/benchmark.csv and DIR/benchmark.md
//                                                      (default DIR: results) and prints the Markdown.
// Environment (quick tries): G2T_BENCH_REPS runs of our planner per scenario (default 20),
// G2T_OMPL_RUNS runs per OMPL planner and scenario (default 10), G2T_OMPL_TIME_LIMIT s per OMPL run
// (default 10), G2T_OMPL_PLANNERS (default "SST,KPIECE1,RRT"), G2T_OUR_TIME_LIMIT s per lattice plan
// (default 120), G2T_SCENARIOS (default "open_area,reverse_parking,parking_lot"), G2T_OMPL_SEED.
//
// Ours: one warm Planner; library load, Planner construction, the swept-footprint table (once per map
// resolution) and each map's collision checker are timed once and reported apart; every run is then a
// fresh plan (the per-goal obstacle-distance field is forgotten before each, so each run pays for it).
// Planning time is the wall time of Planner::plan. Path length: trailer rear-axle arc length.
// OMPL: a fresh planner per run (same SimpleSetup, cleared); time = solve() wall time, which ends at the
// first exact solution (see rig_ompl.cpp); medians over the successful runs; path length = trailer axle
// arc length of the (not simplified) control path at propagation-step resolution.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/control/PathControl.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "footprint_raster.hpp"
#include "g2t/io/map_loader.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/model/equilibrium.hpp"
#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/planner.hpp"
#include "rig_ompl.hpp"

namespace ob = ompl::base;
namespace oc = ompl::control;
using namespace g2t;

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

std::string envOr(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}
double envNumber(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atof(v) : fallback;
}
std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

struct Summary {
  double median = NAN, min = NAN, max = NAN;
};
Summary summarise(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  s.min = v.front();
  s.max = v.back();
  return s;
}

std::string fmt(double v, int decimals = 1) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

bench::RigPose rigPoseOf(const model::Geometry& g, const io::ScenarioState& s) {
  const model::Equilibrium e = model::equilibrium(g, s.steering);
  return {s.x, s.y, s.heading, e.beta3e, e.beta2e};
}

struct OurRow {
  std::string scenario;
  int runs = 0, found = 0;
  std::string status;
  Summary time_ms, heuristic_ms;
  double expanded = NAN, edges = NAN, cost = NAN, length = NAN, switches = NAN;
  double map_precompute_ms = NAN;
  std::optional<io::ScenarioReference> reference;
};

struct OmplRow {
  std::string scenario, planner;
  int runs = 0, solved = 0;
  Summary time_ms, length_m, switches;
  Summary miss;  ///< unsolved runs: the goal distance (m + weighted rad, rig_ompl.cpp) of the closest state
};

/// Our planner on one scenario: `runs` fresh plans with the warm planner.
OurRow runOurs(runtime::Planner& planner, const io::Scenario& sc, const runtime::OccupancyGrid& grid, int runs) {
  OurRow row;
  row.scenario = sc.name;
  row.reference = sc.reference;
  row.runs = runs;
  const auto t0 = Clock::now();
  planner.checkerFor(grid);
  row.map_precompute_ms = msSince(t0);
  const runtime::ContinuousState start{sc.start.x, sc.start.y, sc.start.heading, sc.start.steering};
  const runtime::ContinuousState goal{sc.goal.x, sc.goal.y, sc.goal.heading, sc.goal.steering};
  std::vector<double> times, heuristic;
  for (int i = 0; i < runs; ++i) {
    planner.forgetGoalCache();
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

/// One OMPL planner on one scenario.
OmplRow runOmpl(oc::SimpleSetup& ss, const std::string& scenario, const std::string& name, int runs, double limit_s) {
  OmplRow row;
  row.scenario = scenario;
  row.planner = name;
  row.runs = runs;
  std::vector<double> times, lengths, switches, misses;
  for (int i = 0; i < runs; ++i) {
    ss.clear();
    ss.setPlanner(bench::makePlanner(name, ss.getSpaceInformation()));
    ss.setup();
    const auto t = Clock::now();
    const ob::PlannerStatus st = ss.solve(limit_s);
    const double ms = msSince(t);
    const bool exact = st == ob::PlannerStatus::EXACT_SOLUTION;
    std::fprintf(stderr, "  OMPL %s %s run %d/%d: %s, %.0f ms\n", name.c_str(), scenario.c_str(), i + 1, runs,
                 st.asString().c_str(), ms);
    if (!exact) {
      if (st == ob::PlannerStatus::APPROXIMATE_SOLUTION) misses.push_back(ss.getProblemDefinition()->getSolutionDifference());
      continue;
    }
    ++row.solved;
    times.push_back(ms);
    oc::PathControl path = ss.getSolutionPath();
    int sw = 0;
    double last_v = 0.0;
    for (std::size_t k = 0; k < path.getControlCount(); ++k) {
      const double v = path.getControl(k)->as<oc::RealVectorControlSpace::ControlType>()->values[1] >= 0 ? 1.0 : -1.0;
      if (k > 0 && v != last_v) ++sw;
      last_v = v;
    }
    switches.push_back(sw);
    path.interpolate();
    double len = 0.0;
    for (std::size_t k = 1; k < path.getStateCount(); ++k) {
      const bench::RigPose a = bench::rigPose(path.getState(k - 1)), b = bench::rigPose(path.getState(k));
      len += std::hypot(b.x3 - a.x3, b.y3 - a.y3);
    }
    lengths.push_back(len);
  }
  row.time_ms = summarise(times);
  row.length_m = summarise(lengths);
  row.switches = summarise(switches);
  row.miss = summarise(misses);
  return row;
}

std::string machine() {
  std::string cpu = "unknown CPU";
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  }
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s, %ld cores online (shared), load average %.2f at start", cpu.c_str(),
                sysconf(_SC_NPROCESSORS_ONLN), load[0]);
  return buf;
}
}  // namespace

int main(int argc, char** argv) {
  std::string library_path, out_dir = "results";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--library" && i + 1 < argc) {
      library_path = argv[++i];
    } else if (a == "--out-dir" && i + 1 < argc) {
      out_dir = argv[++i];
    } else {
      std::fprintf(stderr, "usage: %s --library PATH [--out-dir DIR]\n", argv[0]);
      return 2;
    }
  }
  if (library_path.empty()) {
    std::fprintf(stderr, "peer_benchmark: --library PATH is required\n");
    return 2;
  }
  const int our_runs = std::max(1, static_cast<int>(envNumber("G2T_BENCH_REPS", 20)));
  const int ompl_runs = std::max(1, static_cast<int>(envNumber("G2T_OMPL_RUNS", 10)));
  const double ompl_limit_s = envNumber("G2T_OMPL_TIME_LIMIT", 10.0);
  const double our_limit_s = envNumber("G2T_OUR_TIME_LIMIT", 120.0);
  const std::vector<std::string> planners = splitList(envOr("G2T_OMPL_PLANNERS", "SST,KPIECE1,RRT"));
  const std::vector<std::string> scenarios = splitList(envOr("G2T_SCENARIOS", "open_area,reverse_parking,parking_lot"));
  if (const char* seed = std::getenv("G2T_OMPL_SEED")) ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(std::atol(seed)));
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const std::string host = machine();

  // Setup costs of ours, reported apart from planning.
  auto t = Clock::now();
  const schema::Library lib = runtime::loadLibrary(library_path);
  const double load_ms = msSince(t);
  runtime::PlannerOptions popt;
  popt.limits.max_time_s = our_limit_s;
  t = Clock::now();
  runtime::Planner planner(lib, popt);
  const double construct_ms = msSince(t);
  std::fprintf(stderr, "library %s: %zu primitives, load %.0f ms, Planner %.0f ms\n", library_path.c_str(),
               lib.primitives.size(), load_ms, construct_ms);

  struct Loaded {
    io::Scenario sc;
    runtime::OccupancyGrid grid;
  };
  std::vector<Loaded> loaded;
  for (const std::string& name : scenarios) {
    io::Scenario sc = io::loadScenario(std::string(G2T_SOURCE_DIR) + "/configs/scenarios/" + name + ".scenario.yaml");
    runtime::OccupancyGrid grid = io::loadMap(sc.map_path);
    loaded.push_back({std::move(sc), std::move(grid)});
  }
  double table_ms = NAN;
  if (!loaded.empty()) {
    t = Clock::now();
    planner.footprintsFor(loaded.front().grid);  // swept-footprint table: once per resolution / origin phase
    table_ms = msSince(t);
  }

  std::vector<OurRow> ours;
  std::vector<std::string> consistency;
  for (const Loaded& l : loaded) {
    std::fprintf(stderr, "ours: %s, %d runs\n", l.sc.name.c_str(), our_runs);
    ours.push_back(runOurs(planner, l.sc, l.grid, our_runs));
    // The peer's footprint test against the runtime's, at the snapped start and goal lattice states.
    const runtime::CollisionChecker& ck = planner.checkerFor(l.grid);
    for (const io::ScenarioState* s : {&l.sc.start, &l.sc.goal}) {
      const runtime::SnapResult snap =
          runtime::snapToLattice(lib.lattice, {s->x, s->y, s->heading, s->steering});
      const runtime::ContinuousState c = runtime::toContinuous(lib.lattice, snap.state);
      const bench::RigPose p = rigPoseOf(lib.vehicle.geometry, {c.x3, c.y3, c.theta3, c.alpha_e});
      model::Pose<double> pose;
      pose << p.x3, p.y3, p.theta3, p.beta3, p.beta2;
      const bool a = ck.stateFree(snap.state), b = bench::rigFree(l.grid, lib.vehicle, pose);
      consistency.push_back(l.sc.name + (s == &l.sc.start ? " start" : " goal") + ": runtime " +
                            (a ? "free" : "blocked") + ", peer " + (b ? "free" : "blocked"));
    }
  }

  std::vector<OmplRow> ompl_rows;
  for (const Loaded& l : loaded) {
    const model::Geometry& g = lib.vehicle.geometry;
    auto ss = bench::makeRigSetup(l.grid, lib.vehicle, rigPoseOf(g, l.sc.start), rigPoseOf(g, l.sc.goal));
    for (const std::string& name : planners) {
      std::fprintf(stderr, "OMPL %s: %s, %d runs x %.0f s\n", name.c_str(), l.sc.name.c_str(), ompl_runs, ompl_limit_s);
      ompl_rows.push_back(runOmpl(*ss, l.sc.name, name, ompl_runs, ompl_limit_s));
    }
  }

  // ---- CSV: one row per (scenario, planner) ----
  std::filesystem::create_directories(out_dir);
  {
    std::ofstream csv(out_dir + "/benchmark.csv");
    csv << "scenario,planner,runs,successes,success_rate,time_median_ms,time_min_ms,time_max_ms,expanded,"
           "evaluated_edges,cost_m,path_length_m,direction_switches,library_load_ms,footprint_table_ms,"
           "map_precompute_ms,paper_time_ms,paper_expanded_edges\n";
    auto num = [](double v) { return std::isfinite(v) ? fmt(v, 3) : std::string(); };
    for (const OurRow& r : ours) {
      csv << r.scenario << ",lattice," << r.runs << ',' << r.found << ',' << num(double(r.found) / r.runs) << ','
          << num(r.time_ms.median) << ',' << num(r.time_ms.min) << ',' << num(r.time_ms.max) << ','
          << num(r.expanded) << ',' << num(r.edges) << ',' << num(r.cost) << ',' << num(r.length) << ','
          << num(r.switches) << ',' << num(load_ms) << ',' << num(table_ms) << ',' << num(r.map_precompute_ms) << ','
          << (r.reference ? num(r.reference->planning_time_ms) : "") << ','
          << (r.reference ? std::to_string(r.reference->expanded_edges) : "") << '\n';
    }
    for (const OmplRow& r : ompl_rows) {
      csv << r.scenario << ",ompl_" << r.planner << ',' << r.runs << ',' << r.solved << ','
          << num(double(r.solved) / r.runs) << ',' << num(r.time_ms.median) << ',' << num(r.time_ms.min) << ','
          << num(r.time_ms.max) << ",,,," << num(r.length_m.median) << ',' << num(r.switches.median)
          << ",,,,,\n";
    }
  }

  // ---- Markdown ----
  std::ostringstream md;
  md << "# Lattice planner vs OMPL control planners (paper scenarios)\n\n"
     << "Machine: " << host << ". Library: `" << library_path << "` (" << lib.primitives.size()
     << " primitives). Times are wall-clock ms on this shared machine; compare ratios, not absolutes.\n\n";
  md << "## At a glance: ours / OMPL per scenario\n\n"
     << "time ratio = our median planning time / OMPL's median time to first solution (< 1: ours faster); "
        "length ratio = our cost / OMPL's median trailer path length (< 1: ours shorter; our cost also "
        "counts backward and switch penalties). OMPL medians over its solved runs only.\n\n"
     << "| scenario | planner | OMPL solved | ours ms | OMPL ms | time ratio | our cost m | OMPL length m | length ratio |\n"
     << "| --- | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const OmplRow& o : ompl_rows) {
    const OurRow* r = nullptr;
    for (const OurRow& x : ours) {
      if (x.scenario == o.scenario) r = &x;
    }
    const double our_t = r ? r->time_ms.median : NAN, our_c = r ? r->cost : NAN;
    md << "| " << o.scenario << " | " << o.planner << " | " << o.solved << "/" << o.runs << " | " << fmt(our_t, 0)
       << " | " << fmt(o.time_ms.median, 0) << " | " << fmt(our_t / o.time_ms.median, 2) << " | " << fmt(our_c)
       << " | " << fmt(o.length_m.median) << " | " << fmt(our_c / o.length_m.median, 2) << " |\n";
  }
  md << "\n## Ours: lattice planner (warm Planner, fresh plan per run)\n\n"
     << "| scenario | found | median ms | min ms | max ms | of which obstacle field ms (median) | expanded | "
        "evaluated edges | cost m | path length m | direction switches | paper ms | paper expanded edges |\n"
     << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const OurRow& r : ours) {
    md << "| " << r.scenario << " | " << r.found << "/" << r.runs << (r.found < r.runs ? " (" + r.status + ")" : "")
       << " | " << fmt(r.time_ms.median, 0) << " | " << fmt(r.time_ms.min, 0) << " | " << fmt(r.time_ms.max, 0)
       << " | " << fmt(r.heuristic_ms.median, 0) << " | " << fmt(r.expanded, 0) << " | " << fmt(r.edges, 0) << " | "
       << fmt(r.cost) << " | " << fmt(r.length) << " | " << fmt(r.switches, 0) << " | "
       << (r.reference ? fmt(r.reference->planning_time_ms, 0) : "-") << " | "
       << (r.reference ? std::to_string(r.reference->expanded_edges) : "-") << " |\n";
  }
  md << "\nSetup, once (not in the planning times): library load " << fmt(load_ms, 0) << " ms, Planner construction "
     << fmt(construct_ms, 0) << " ms, swept-footprint table (once per map resolution) " << fmt(table_ms, 0)
     << " ms; per-map collision checker:";
  for (const OurRow& r : ours) md << " " << r.scenario << " " << fmt(r.map_precompute_ms, 0) << " ms;";
  md << " paper figures: " << (ours.empty() || !ours.front().reference ? "-" : ours.front().reference->cpu) << ".\n";
  md << "\n## OMPL peer (SE2 x R^2, eq. (1) by RK4, same footprint, " << fmt(ompl_limit_s, 0) << " s limit per run)\n\n"
     << "| scenario | planner | success rate | median ms to first solution | min ms | max ms | median path length m | "
        "median direction switches | unsolved: median closest goal distance |\n"
     << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const OmplRow& o : ompl_rows) {
    md << "| " << o.scenario << " | " << o.planner << " | " << o.solved << "/" << o.runs << " | "
       << fmt(o.time_ms.median, 0) << " | " << fmt(o.time_ms.min, 0) << " | " << fmt(o.time_ms.max, 0) << " | "
       << fmt(o.length_m.median) << " | " << fmt(o.switches.median, 0) << " | " << fmt(o.miss.median, 2) << " |\n";
  }
  md << "\nClosest goal distance of an unsolved run: position error m + 5 m/rad x (|theta3 error| + |beta3 "
        "error| + |beta2 error|) of the state nearest the goal (the goal needs <= 0.5 m and <= 0.1 rad each).\n";
  md << "\nFootprint consistency (peer raster vs runtime checker at the snapped start / goal):";
  for (const std::string& c : consistency) md << " " << c << ";";
  md << "\n\nCaveats: OMPL's controls are piecewise-constant steering (no steering-rate or acceleration limit, unlike "
        "the primitives), its goal is a 0.5 m / 0.1 rad box while ours is an exact lattice state, its paths are "
        "not simplified, and its validity is checked every propagation step (0.2 m of truck travel) rather "
        "than over a conservatively swept footprint.\n";
  {
    std::ofstream out(out_dir + "/benchmark.md");
    out << md.str();
  }
  std::cout << md.str();
  return 0;
}
