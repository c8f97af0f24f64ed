// The paper's three scenarios (Section V) planned with the real library: /work/libs/paper.h5, or the
// file named by the environment variable G2T_LIBRARY. Without a library file nothing is registered and
// the program says so and exits 0.
//
// Reported separately:
//   BM_LibraryLoad             reading + validating the HDF5 library (once per process in a real system)
//   BM_PlannerConstruction     the Planner on a loaded library: validation, motion set and the heuristic's
//                              per-library bounds (directional D_u, lateral bound), once per process
//   BM_MapPrecompute/<name>    per-map work: swept-footprint table (per resolution / origin phase) and the
//                              collision checker (linear offsets + distance transform) for that map
//   BM_Plan/<name>             one plan with everything per-map cached, 20 repetitions (use the median);
//                              includes the per-goal obstacle-distance field, which is forgotten before
//                              every iteration. Counters: expanded, edges, rescans (partial-expansion
//                              tokens taken up), cost, heuristic_prepare_ms,
//                              h_start (the heuristic at the start; its ratio to cost shows how informed
//                              the search is).
//   peak_rss_mb                getrusage peak resident set size of the process after the run.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "g2t/io/map_loader.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/planner_access.hpp"

using namespace g2t::runtime;

namespace {
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string libraryPath() {
  const char* env = std::getenv("G2T_LIBRARY");
  return env && *env ? env : "/work/libs/paper.h5";
}

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kB
}

struct Loaded {
  g2t::io::Scenario scenario;
  OccupancyGrid grid;
};

const g2t::schema::Library& library() {
  static const g2t::schema::Library lib = loadLibrary(libraryPath());
  return lib;
}
Planner& planner() {
  static Planner p(library());
  return p;
}
const Loaded& scenario(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Loaded>> cache;
  auto& slot = cache[name];
  if (!slot) {
    const std::string path = std::string(G2T_SOURCE_DIR) + "/configs/scenarios/" + name + ".scenario.yaml";
    g2t::io::Scenario sc = g2t::io::loadScenario(path);
    OccupancyGrid grid = g2t::io::loadMap(sc.map_path);
    slot = std::make_unique<Loaded>(Loaded{std::move(sc), std::move(grid)});
  }
  return *slot;
}

void BM_LibraryLoad(benchmark::State& st) {
  for (auto _ : st) {
    const g2t::schema::Library lib = loadLibrary(libraryPath());
    benchmark::DoNotOptimize(lib.primitives.size());
  }
}

void BM_PlannerConstruction(benchmark::State& st) {
  for (auto _ : st) {
    Planner p(library());
    benchmark::DoNotOptimize(internal::Access::primitives(p).size());
  }
}

void BM_MapPrecompute(benchmark::State& st, const std::string& name) {
  const Loaded& sc = scenario(name);
  for (auto _ : st) {
    const auto t0 = Clock::now();
    SweptFootprints fp(internal::Access::primitives(planner()), sc.grid);
    const double fp_s = secondsSince(t0);
    const auto t1 = Clock::now();
    CollisionChecker checker(fp, sc.grid);
    const double ck_s = secondsSince(t1);
    benchmark::DoNotOptimize(checker.stateFree({0, 0, 0, 0}));
    st.counters["footprint_table_ms"] = fp_s * 1e3;
    st.counters["checker_ms"] = ck_s * 1e3;
    st.counters["table_cells_M"] = static_cast<double>(fp.totalCells()) * 1e-6;
  }
}

void BM_Plan(benchmark::State& st, const std::string& name) {
  const Loaded& sc = scenario(name);
  Planner& p = planner();
  p.prepareMap(sc.grid);  // per-map precomputation, not timed here
  const ContinuousState start{sc.scenario.start.x, sc.scenario.start.y, sc.scenario.start.heading,
                              sc.scenario.start.steering};
  const ContinuousState goal{sc.scenario.goal.x, sc.scenario.goal.y, sc.scenario.goal.heading,
                             sc.scenario.goal.steering};
  PlanResult r;
  for (auto _ : st) {
    internal::Access::forgetGoalCache(p);
    r = p.plan(sc.grid, start, goal);
    if (r.status != PlanStatus::kFound) {
      st.SkipWithError(toString(r.status));
      break;
    }
  }
  st.counters["expanded"] = static_cast<double>(r.stats.expanded);
  st.counters["edges"] = static_cast<double>(r.stats.evaluated_edges);
  st.counters["rescans"] = static_cast<double>(r.stats.rescans);
  st.counters["cost"] = r.cost;
  st.counters["heuristic_prepare_ms"] = r.heuristic_prepare_s * 1e3;
  st.counters["h_start"] = internal::Access::heuristic(p).estimate(r.start.state, r.goal.state);  // vs cost: heuristic quality
  st.counters["peak_rss_mb"] = peakRssMb();
}
}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (!std::filesystem::exists(libraryPath())) {
    std::printf("bench_paper_scenarios: library %s not found (set G2T_LIBRARY); nothing to run\n",
                libraryPath().c_str());
    return 0;
  }
  benchmark::RegisterBenchmark("BM_LibraryLoad", BM_LibraryLoad)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);
  benchmark::RegisterBenchmark("BM_PlannerConstruction", BM_PlannerConstruction)
      ->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);
  for (const char* name : {"open_area", "reverse_parking", "parking_lot"}) {
    benchmark::RegisterBenchmark((std::string("BM_MapPrecompute/") + name).c_str(), BM_MapPrecompute, std::string(name))
        ->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1);
  }
  // Repetitions: 20 by default (the median is the figure to quote); G2T_BENCH_REPS overrides for quick runs.
  const char* reps_env = std::getenv("G2T_BENCH_REPS");
  const int reps = reps_env ? std::max(1, std::atoi(reps_env)) : 20;
  for (const char* name : {"open_area", "reverse_parking", "parking_lot"}) {
    benchmark::RegisterBenchmark((std::string("BM_Plan/") + name).c_str(), BM_Plan, std::string(name))
        ->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(reps)->ReportAggregatesOnly(true);
  }
  if (std::getenv("G2T_BENCH_VERBOSE")) {
    const EuclideanHeuristic eu(library());
    const InformedHeuristic h(library(), eu);
    std::printf("kappa_max %.4f rad/m (turning around costs >= %.1f m)\n", h.headingRate(), M_PI / h.headingRate());
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("peak_rss_mb %.1f\n", peakRssMb());
  return 0;
}
