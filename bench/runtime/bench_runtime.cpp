// Micro-benchmarks of the runtime's hot paths: one primitive's collision check, one A* search (reported
// per expansion), one heuristic look-up, and the swept-footprint precomputation, on the synthetic test
// library. With the paper library (G2T_LIBRARY or /work/libs/paper.h5) also one motionFree on each paper
// map (BM_PaperMotionFree/<map>: mean over 4096 random (free start state, motion) queries; quote the
// median of the repetitions) and the table build for the paper library (BM_PaperFootprintBuild).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "g2t/runtime/lookup_heuristic.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/planner_access.hpp"
#include "heuristic_table.hpp"
#include "synthetic_library.hpp"
#ifdef G2T_BENCH_PAPER_MAPS
#include "g2t/io/map_loader.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/runtime/library_loader.hpp"
#endif

using namespace g2t::runtime;

namespace {
struct World {
  g2t::schema::Library lib = synth::makeSyntheticLibrary();
  PrimitiveSet set{lib};
  OccupancyGrid grid = [] {
    // 40 m x 40 m at 0.25 m with two walls between start (10, 10) m and goal (30, 20) m.
    std::vector<uint8_t> c(160 * 160, 0);
    for (int y = 0; y < 90; ++y) c[y * 160 + 75] = 1;
    for (int x = 60; x < 120; ++x) c[120 * 160 + x] = 1;
    return OccupancyGrid(160, 160, 0.25, 0, 0, c);
  }();
  SweptFootprints fp{set, grid};
  g2t::schema::HeuristicTable table = synth::buildHeuristicTable(set, 4, 16.0);
};
World& world() {
  static World w;
  return w;
}
}  // namespace

static void BM_MotionCollisionCheck(benchmark::State& st) {
  auto& w = world();
  const CollisionChecker c(w.fp, w.grid);
  // (20 m, 20 m): the standing rig is free; the motions that reach the wall at x = 18.75 m are not
  // (counter free_fraction).
  const LatticeState s{40, 40, 0, 1};
  const uint32_t b = w.set.motionsBegin(0, 1), n = w.set.motionsEnd(0, 1) - b;
  std::size_t cells = 0, runs = 0;
  for (uint32_t m = b; m < b + n; ++m) {
    runs += static_cast<std::size_t>(w.fp.motionRunsEnd(m) - w.fp.motionRunsBegin(m));
    for (const FootprintRun* r = w.fp.motionRunsBegin(m); r != w.fp.motionRunsEnd(m); ++r) {
      cells += static_cast<std::size_t>(r->dx_end - r->dx_begin);
    }
  }
  uint32_t i = 0;
  std::size_t free = 0;
  for (auto _ : st) {
    const uint32_t m = b + (i++ % n);
    const bool f = c.motionFree(s, m);
    free += f;
    benchmark::DoNotOptimize(f);
  }
  if (!c.stateFree(s)) st.SkipWithError("benchmark state is not free");
  st.counters["free_fraction"] = static_cast<double>(free) / static_cast<double>(st.iterations());
  st.counters["cells_per_check"] = static_cast<double>(cells) / n;
  st.counters["runs_per_check"] = static_cast<double>(runs) / n;
}
BENCHMARK(BM_MotionCollisionCheck);

static void BM_AStarEuclidean(benchmark::State& st) {
  auto& w = world();
  const EuclideanHeuristic h(w.lib);
  AStarSearch search(w.set, h);
  const CollisionChecker c(w.fp, w.grid);
  std::size_t expanded = 0;
  for (auto _ : st) {
    const SearchResult r = search.search(c, {20, 20, 0, 1}, {60, 40, 4, 1});
    if (r.status != PlanStatus::kFound) st.SkipWithError(toString(r.status));
    expanded += r.stats.expanded;
    benchmark::DoNotOptimize(r.cost);
  }
  st.counters["expanded"] = static_cast<double>(expanded) / st.iterations();
  st.counters["per_expansion"] =
      benchmark::Counter(static_cast<double>(expanded), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_AStarEuclidean)->Unit(benchmark::kMillisecond);

static void BM_AStarLookupTable(benchmark::State& st) {
  auto& w = world();
  const LookupTableHeuristic h(w.lib.lattice, w.table, EuclideanHeuristic(w.lib));
  AStarSearch search(w.set, h);
  const CollisionChecker c(w.fp, w.grid);
  std::size_t expanded = 0;
  for (auto _ : st) {
    const SearchResult r = search.search(c, {20, 20, 0, 1}, {60, 40, 4, 1});
    if (r.status != PlanStatus::kFound) st.SkipWithError(toString(r.status));
    expanded += r.stats.expanded;
    benchmark::DoNotOptimize(r.cost);
  }
  st.counters["expanded"] = static_cast<double>(expanded) / st.iterations();
  st.counters["per_expansion"] =
      benchmark::Counter(static_cast<double>(expanded), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_AStarLookupTable)->Unit(benchmark::kMillisecond);

static void BM_LookupHeuristic(benchmark::State& st) {
  auto& w = world();
  const LookupTableHeuristic h(w.lib.lattice, w.table, EuclideanHeuristic(w.lib));
  std::mt19937 rng(5);
  std::vector<std::pair<LatticeState, LatticeState>> q;
  for (int k = 0; k < 1024; ++k) {
    q.push_back({{static_cast<int32_t>(rng() % 9), static_cast<int32_t>(rng() % 9), static_cast<int16_t>(rng() % 16),
                  static_cast<int16_t>(rng() % 3)},
                 {4, 4, static_cast<int16_t>(rng() % 16), 1}});
  }
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& [a, b] = q[i++ & 1023];
    benchmark::DoNotOptimize(h.estimate(a, b));
  }
}
BENCHMARK(BM_LookupHeuristic);

static void BM_SweptFootprintBuild(benchmark::State& st) {
  auto& w = world();
  for (auto _ : st) {
    const SweptFootprints fp(w.set, 0.25, 0.0, 0.0);
    benchmark::DoNotOptimize(fp.totalCells());
  }
  st.counters["motions"] = static_cast<double>(w.set.size());
}
BENCHMARK(BM_SweptFootprintBuild)->Unit(benchmark::kMillisecond);

#ifdef G2T_BENCH_PAPER_MAPS
namespace {
std::string paperLibraryPath() {
  const char* env = std::getenv("G2T_LIBRARY");
  return env && *env ? env : "/work/libs/paper.h5";
}

struct Paper {
  g2t::schema::Library lib = loadLibrary(paperLibraryPath());
  PrimitiveSet set{lib};
  std::map<std::string, OccupancyGrid> grids;
  std::unique_ptr<SweptFootprints> fp;  // one table serves every map of the same resolution / phase
  double build_s = 0.0;
};
Paper& paper() {
  static Paper p;
  return p;
}
const OccupancyGrid& paperGrid(const std::string& name) {
  Paper& p = paper();
  auto it = p.grids.find(name);
  if (it == p.grids.end()) {
    const std::string path = std::string(G2T_SOURCE_DIR) + "/configs/scenarios/" + name + ".scenario.yaml";
    const auto sc = g2t::io::loadScenario(path);
    it = p.grids.emplace(name, g2t::io::loadMap(sc.map_path)).first;
  }
  return it->second;
}
const SweptFootprints& paperTable(const OccupancyGrid& grid) {
  Paper& p = paper();
  if (!p.fp || !p.fp->compatibleWith(grid)) {
    const auto t0 = std::chrono::steady_clock::now();
    p.fp = std::make_unique<SweptFootprints>(p.set, grid);
    p.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return *p.fp;
}
}  // namespace

static void BM_PaperMotionFree(benchmark::State& st, const std::string& name) {
  const OccupancyGrid& grid = paperGrid(name);
  const SweptFootprints& fp = paperTable(grid);
  const PrimitiveSet& set = paper().set;
  const CollisionChecker c(fp, grid);
  // Queries like A*'s: a random start state whose standing rig is free, and one of its motions.
  std::mt19937 rng(11);
  const int k = fp.cellsPerLatticeStep();
  std::vector<std::pair<LatticeState, uint32_t>> q;
  while (q.size() < 4096) {
    const LatticeState s{static_cast<int32_t>(rng() % static_cast<uint32_t>(grid.width() / k)),
                         static_cast<int32_t>(rng() % static_cast<uint32_t>(grid.height() / k)),
                         static_cast<int16_t>(rng() % static_cast<uint32_t>(set.headingCount())),
                         static_cast<int16_t>(rng() % static_cast<uint32_t>(set.alphaCount()))};
    const uint32_t b = set.motionsBegin(s.heading, s.alpha), n = set.motionsEnd(s.heading, s.alpha) - b;
    if (n == 0 || !c.stateFree(s)) continue;
    q.push_back({s, b + static_cast<uint32_t>(rng() % n)});
  }
  std::size_t i = 0, free = 0;
  for (auto _ : st) {
    const auto& [s, m] = q[i++ & 4095];
    const bool f = c.motionFree(s, m);
    free += f;
    benchmark::DoNotOptimize(f);
  }
  st.counters["free_fraction"] = static_cast<double>(free) / static_cast<double>(st.iterations());
  st.counters["table_cells_M"] = static_cast<double>(fp.totalCells()) * 1e-6;
  st.counters["table_MB"] = static_cast<double>(fp.memoryBytes()) * 1e-6;
  st.counters["checker_MB"] = static_cast<double>(c.memoryBytes()) * 1e-6;
}

// Args: worker threads (0: all cores, 1: the single-thread CPU cost), symmetric reuse (1) or rasterise
// every motion (0).
static void BM_PaperFootprintBuild(benchmark::State& st) {
  const OccupancyGrid& grid = paperGrid("parking_lot");
  SweptFootprintOptions opt;
  opt.threads = static_cast<int>(st.range(0));
  opt.reuse_symmetries = st.range(1) != 0;
  for (auto _ : st) {
    const SweptFootprints fp(paper().set, grid, opt);
    benchmark::DoNotOptimize(fp.totalCells());
    st.counters["table_cells_M"] = static_cast<double>(fp.totalCells()) * 1e-6;
    st.counters["table_runs_M"] = static_cast<double>(fp.totalRuns()) * 1e-6;
    st.counters["table_MB"] = static_cast<double>(fp.memoryBytes()) * 1e-6;
    st.counters["reused_motions"] = static_cast<double>(fp.reusedMotionCount());
  }
}
#endif

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
#ifdef G2T_BENCH_PAPER_MAPS
  if (std::filesystem::exists(paperLibraryPath())) {
    for (const char* name : {"open_area", "reverse_parking", "parking_lot"}) {
      benchmark::RegisterBenchmark((std::string("BM_PaperMotionFree/") + name).c_str(), BM_PaperMotionFree,
                                   std::string(name))
          ->Repetitions(5)
          ->ReportAggregatesOnly(true);
    }
    benchmark::RegisterBenchmark("BM_PaperFootprintBuild", BM_PaperFootprintBuild)
        ->ArgNames({"threads", "reuse"})
        ->Args({0, 1})
        ->Args({1, 1})
        ->Args({1, 0})
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->Repetitions(3)
        ->ReportAggregatesOnly(true);
  } else {
    std::printf("bench_runtime: paper library %s not found (set G2T_LIBRARY); paper-map benchmarks skipped\n",
                paperLibraryPath().c_str());
  }
#endif
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
