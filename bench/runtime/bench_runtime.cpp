// Micro-benchmarks of the runtime's hot paths: one primitive's collision check, one A* search (reported
// per expansion), one heuristic look-up, and the swept-footprint precomputation.
#include <benchmark/benchmark.h>

#include <random>

#include "g2t/runtime/lookup_heuristic.hpp"
#include "g2t/runtime/planner.hpp"
#include "heuristic_table.hpp"
#include "synthetic_library.hpp"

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
  const LatticeState s{40, 40, 0, 1};  // (20 m, 20 m): free, so every check runs to the end
  const uint32_t b = w.set.motionsBegin(0, 1), n = w.set.motionsEnd(0, 1) - b;
  uint32_t i = 0;
  std::size_t cells = 0;
  for (auto _ : st) {
    const uint32_t m = b + (i++ % n);
    cells += w.fp.motionEnd(m) - w.fp.motionBegin(m);
    benchmark::DoNotOptimize(c.motionFree(s, m));
  }
  if (!c.stateFree(s)) st.SkipWithError("benchmark state is not free");
  st.counters["cells_per_check"] = static_cast<double>(cells) / st.iterations();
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

BENCHMARK_MAIN();
