// peer_benchmark: our lattice planner and OMPL's control-based planners (SST, KPIECE1, RRT) on the paper's
// three scenarios (configs/scenarios), same vehicle model (eq. 1), same footprint, side by side in one
// process, so that the ratios are measured on the same (shared, noisy) machine at the same time.
//
//   peer_benchmark --library PATH [--out-dir DIR]      writes DIR/benchmark.csv and DIR/benchmark.md
//                                                      (default DIR: results) and prints the Markdown.
// Environment (defaults are the minimums or the reasoned choices of bench/ompl/README.md):
//   G2T_BENCH_REPS       runs of our planner per scenario (20: the minimum for a median/min/max)
//   G2T_OMPL_RUNS        runs per OMPL planner and scenario (10: the minimum for a success rate)
//   G2T_OMPL_TIME_LIMIT  s per OMPL run (10: the limit)
//   G2T_OMPL_PLANNERS    "SST,KPIECE1,RRT" (the three)
//   G2T_OMPL_STEP_M      propagation step, m of truck travel (0.2: below the 0.25 m map cell)
//   G2T_OMPL_CONTROL_M   "min,max" m a control is held (1,10: see rig_ompl.hpp)
//   G2T_OMPL_GOAL_BIAS   goal bias of all three planners (0.05: OMPL's recommendation)
//   G2T_OMPL_SEED        OMPL's random seed (unset: OMPL picks one; set it to repeat a run exactly)
//   G2T_OUR_TIME_LIMIT   s per lattice plan (120: far above any paper time; a plan that long is a bug)
//   G2T_SCENARIOS        "open_area,reverse_parking,parking_lot" (the paper's three)
//
// Ours: one warm Planner; library load, Planner construction, the swept-footprint table (once per map
// resolution) and each map's collision checker are timed once and reported apart (peer_runs.hpp).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "footprint_raster.hpp"
#include "g2t/io/map_loader.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/model/equilibrium.hpp"
#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/planner_access.hpp"
#include "peer_report.hpp"
#include "peer_runs.hpp"
#include "rig_ompl.hpp"

using namespace g2t;
using bench::envNumber;
using bench::envOr;

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

bench::RigPose rigPoseOf(const model::Geometry& g, const io::ScenarioState& s) {
  const model::Equilibrium e = model::equilibrium(g, s.steering);
  return {s.x, s.y, s.heading, e.beta3e, e.beta2e};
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
  std::snprintf(buf, sizeof buf, "%s, %ld cores online (shared), load average %.2f at their start", cpu.c_str(),
                sysconf(_SC_NPROCESSORS_ONLN), load[0]);
  return buf;
}

/// The OMPL options from the environment (header of this file).
bench::RigOmplOptions omplOptions() {
  bench::RigOmplOptions o;
  o.propagation_step_m = envNumber("G2T_OMPL_STEP_M", o.propagation_step_m);
  o.goal_bias = envNumber("G2T_OMPL_GOAL_BIAS", o.goal_bias);
  const std::vector<std::string> c = bench::splitList(envOr("G2T_OMPL_CONTROL_M", ""));
  if (!c.empty()) {
    if (c.size() != 2) throw std::invalid_argument("G2T_OMPL_CONTROL_M must be \"min,max\" in metres");
    o.min_control_steps = static_cast<unsigned>(std::max(1.0, std::round(std::atof(c[0].c_str()) / o.propagation_step_m)));
    o.max_control_steps = static_cast<unsigned>(std::round(std::atof(c[1].c_str()) / o.propagation_step_m));
  }
  if (!(o.propagation_step_m > 0) || o.max_control_steps < o.min_control_steps || o.goal_bias < 0 || o.goal_bias > 1) {
    throw std::invalid_argument("OMPL options out of range (G2T_OMPL_STEP_M, G2T_OMPL_CONTROL_M, G2T_OMPL_GOAL_BIAS)");
  }
  return o;
}

struct Loaded {
  io::Scenario sc;
  runtime::OccupancyGrid grid;
};

/// The peer's footprint test against the runtime's, at the snapped start and goal lattice states.
void checkConsistency(const schema::Library& lib, const Loaded& l, const runtime::CollisionChecker& ck,
                      std::vector<std::string>& out) {
  for (const io::ScenarioState* s : {&l.sc.start, &l.sc.goal}) {
    const runtime::SnapResult snap = runtime::snapToLattice(lib.lattice, {s->x, s->y, s->heading, s->steering});
    const runtime::ContinuousState c = runtime::toContinuous(lib.lattice, snap.state);
    const bench::RigPose p = rigPoseOf(lib.vehicle.geometry, {c.x3, c.y3, c.theta3, c.alpha_e});
    model::Pose<double> pose;
    pose << p.x3, p.y3, p.theta3, p.beta3, p.beta2;
    const bool a = ck.stateFree(snap.state), b = bench::rigFree(l.grid, lib.vehicle, pose);
    out.push_back(l.sc.name + (s == &l.sc.start ? " start" : " goal") + ": runtime " + (a ? "free" : "blocked") +
                  ", peer " + (b ? "free" : "blocked"));
  }
}
}  // namespace

int main(int argc, char** argv) try {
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
  const double our_limit_s = envNumber("G2T_OUR_TIME_LIMIT", 120.0);
  const std::vector<std::string> planners = bench::splitList(envOr("G2T_OMPL_PLANNERS", "SST,KPIECE1,RRT"));
  const std::vector<std::string> scenarios =
      bench::splitList(envOr("G2T_SCENARIOS", "open_area,reverse_parking,parking_lot"));
  if (const char* seed = std::getenv("G2T_OMPL_SEED")) ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(std::atol(seed)));
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

  bench::PeerReport rep;
  rep.machine = machine();
  rep.library_path = library_path;
  rep.ompl_limit_s = envNumber("G2T_OMPL_TIME_LIMIT", 10.0);
  rep.ompl_options = omplOptions();

  // Setup costs of ours, reported apart from planning.
  auto t = Clock::now();
  const schema::Library lib = runtime::loadLibrary(library_path);
  rep.load_ms = msSince(t);
  rep.primitives = lib.primitives.size();
  runtime::PlannerOptions popt;
  popt.limits.max_time_s = our_limit_s;
  t = Clock::now();
  runtime::Planner planner(lib, popt);
  rep.construct_ms = msSince(t);
  std::fprintf(stderr, "library %s: %zu primitives, load %.0f ms, Planner %.0f ms\n", library_path.c_str(),
               rep.primitives, rep.load_ms, rep.construct_ms);

  std::vector<Loaded> loaded;
  for (const std::string& name : scenarios) {
    io::Scenario sc = io::loadScenario(std::string(G2T_SOURCE_DIR) + "/configs/scenarios/" + name + ".scenario.yaml");
    runtime::OccupancyGrid grid = io::loadMap(sc.map_path);
    loaded.push_back({std::move(sc), std::move(grid)});
  }
  if (!loaded.empty()) {
    t = Clock::now();
    planner.prepareMap(loaded.front().grid);  // per-map precomputation
    rep.table_ms = msSince(t);
  }

  for (const Loaded& l : loaded) {
    std::fprintf(stderr, "ours: %s, %d runs\n", l.sc.name.c_str(), our_runs);
    rep.ours.push_back(bench::runOurs(planner, l.sc, l.grid, our_runs));
    checkConsistency(lib, l, runtime::internal::Access::checkerFor(planner, l.grid), rep.consistency);
  }

  for (const Loaded& l : loaded) {
    const model::Geometry& g = lib.vehicle.geometry;
    auto ss = bench::makeRigSetup(l.grid, lib.vehicle, rigPoseOf(g, l.sc.start), rigPoseOf(g, l.sc.goal),
                                  rep.ompl_options);
    for (const std::string& name : planners) {
      if (!rep.planner_settings.count(name)) {
        rep.planner_settings[name] =
            bench::plannerSettings(*bench::makePlanner(name, ss->getSpaceInformation(), rep.ompl_options));
      }
      std::fprintf(stderr, "OMPL %s: %s, %d runs x %.0f s\n", name.c_str(), l.sc.name.c_str(), ompl_runs,
                   rep.ompl_limit_s);
      rep.ompl.push_back(bench::runOmpl(*ss, l.sc.name, name, ompl_runs, rep.ompl_limit_s, rep.ompl_options));
    }
  }

  std::filesystem::create_directories(out_dir);
  bench::writeCsv(out_dir + "/benchmark.csv", rep);
  const std::string md = bench::markdown(rep);
  std::ofstream(out_dir + "/benchmark.md") << md;
  std::cout << md;
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "peer_benchmark: %s\n", e.what());
  return 1;
}
