// Reduction (Section IV-B) and heuristic-table (HLUT) build times, on the synthetic library of the
// runtime tests and, if present, a factory library file (env G2T_LIBRARY, else G2T_BENCH_LIBRARY, default
// /work/libs/paper.h5; the file benchmarks are skipped when it is absent). Its reduced_away flags and table
// are ignored: both are recomputed. Each benchmark reports the figures as counters: |P|, |P'|, per-start
// ranges, table bytes, and a digest of the result (removed set + replacements, table contents) that must
// not depend on the thread count.
// The target is reduction + HLUT of the paper library (5520 primitives, R = 10 m, C = 120 m) in 5 s wall on
// 2 cores: BM_ReduceAndTable/1/2.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sys/stat.h>

#include "g2t/factory/config.hpp"
#include "g2t/factory/heuristic_table.hpp"
#include "g2t/factory/reduction.hpp"
#include "g2t/schema/library_io.hpp"
#include "synthetic_library.hpp"

namespace {

using g2t::schema::Library;

const Library* fileLibrary() {
  static const Library* lib = [] () -> const Library* {
    const char* env = std::getenv("G2T_LIBRARY");
    if (!env) env = std::getenv("G2T_BENCH_LIBRARY");
    const std::string path = env ? env : "/work/libs/paper.h5";
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return nullptr;
    g2t::schema::ReadOptions opt;
    opt.load_trajectories = false;
    opt.load_ocps = false;
    opt.load_heuristic = false;
    return new Library(g2t::schema::readLibrary(path, opt));
  }();
  return lib;
}

const Library& synthetic() {
  static const Library lib = g2t::runtime::synth::makeSyntheticLibrary();
  return lib;
}

const Library* pick(int which) { return which == 0 ? &synthetic() : fileLibrary(); }

// FNV-1a over the removed set with replacements, and over the table's floats (24 bits each, so that the
// counters, doubles, print them exactly).
double digest(const Library& lib) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](uint64_t v) { h = (h ^ v) * 1099511628211ull; };
  for (const auto& p : lib.primitives) {
    mix(p.reduced_away);
    for (const int32_t r : p.replaced_by) mix(static_cast<uint64_t>(r));
  }
  return static_cast<double>(h & 0xFFFFFF);
}
double digest(const g2t::schema::HeuristicTable& t) {
  uint64_t h = 1469598103934665603ull;
  for (const float v : t.cost) {
    uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  }
  return static_cast<double>(h & 0xFFFFFF);
}

// range(0): library (0 synthetic, 1 file); range(1): threads.
void BM_Reduce(benchmark::State& state) {
  const Library* src = pick(static_cast<int>(state.range(0)));
  if (!src) return state.SkipWithError("no library file");
  g2t::factory::ReductionReport r;
  Library lib;
  for (auto _ : state) {
    state.PauseTiming();
    lib = *src;
    state.ResumeTiming();
    r = g2t::factory::reducePrimitives(lib, g2t::factory::ReductionConfig{}.m, static_cast<int>(state.range(1)));
  }
  state.counters["digest"] = digest(lib);
  state.counters["expanded"] = static_cast<double>(r.expanded);
  state.counters["P"] = static_cast<double>(r.primitives_before);
  state.counters["P_reduced"] = static_cast<double>(r.primitives_after);
  state.counters["percent"] = r.reduction_percent;
  state.counters["min_before"] = r.min_per_start_before;
  state.counters["max_before"] = r.max_per_start_before;
  state.counters["min_after"] = r.min_per_start_after;
  state.counters["max_after"] = r.max_per_start_after;
  state.counters["searches"] = static_cast<double>(r.searches);
  std::cerr << g2t::factory::toString(r) << "\n";
}

// range(0): library (0 synthetic, 1 file); range(1): threads; range(2): radius in dm (0 = config default);
// range(3): cost cap in m (0 = the default cap). Counter clipped_pct: entries at the cap (less informative).
void BM_HeuristicTable(benchmark::State& state) {
  const Library* src = pick(static_cast<int>(state.range(0)));
  if (!src) return state.SkipWithError("no library file");
  Library lib = *src;
  g2t::factory::reducePrimitives(lib, g2t::factory::ReductionConfig{}.m);
  const double radius = state.range(2) > 0 ? state.range(2) / 10.0 : g2t::factory::ReductionConfig{}.heuristic_radius_m;
  const int threads = static_cast<int>(state.range(1));
  g2t::schema::HeuristicTable t;
  for (auto _ : state) {
    t = state.range(3) > 0 ? g2t::factory::buildHeuristicTable(lib, radius, threads, static_cast<double>(state.range(3)))
                           : g2t::factory::buildHeuristicTable(lib, radius, threads);
  }
  std::size_t clipped = 0;
  for (float v : t.cost) clipped += v >= static_cast<float>(t.cost_cap_m);
  state.counters["clipped_pct"] = t.cost.empty() ? 0.0 : 100.0 * static_cast<double>(clipped) / t.cost.size();
  state.counters["radius_m"] = radius;
  state.counters["bytes"] = static_cast<double>(g2t::factory::heuristicTableBytes(t));
  state.counters["slabs"] = static_cast<double>(t.start_heading.size());
  state.counters["cap_m"] = t.cost_cap_m;
  state.counters["digest"] = digest(t);
}

// The target: reduction (m from the config) + table (R = 10 m, C = 120 m) of the file library.
// range(0): library; range(1): threads for both.
void BM_ReduceAndTable(benchmark::State& state) {
  const Library* src = pick(static_cast<int>(state.range(0)));
  if (!src) return state.SkipWithError("no library file");
  const int threads = static_cast<int>(state.range(1));
  Library lib;
  g2t::factory::ReductionReport r;
  g2t::schema::HeuristicTable t;
  for (auto _ : state) {
    state.PauseTiming();
    lib = *src;
    state.ResumeTiming();
    r = g2t::factory::reducePrimitives(lib, g2t::factory::ReductionConfig{}.m, threads);
    t = g2t::factory::buildHeuristicTable(lib, 10.0, threads, 120.0);
  }
  state.counters["P"] = static_cast<double>(r.primitives_before);
  state.counters["P_reduced"] = static_cast<double>(r.primitives_after);
  state.counters["min_after"] = r.min_per_start_after;
  state.counters["max_after"] = r.max_per_start_after;
  state.counters["reduction_s"] = r.seconds;
  state.counters["bytes"] = static_cast<double>(g2t::factory::heuristicTableBytes(t));
  state.counters["digest_red"] = digest(lib);
  state.counters["digest_table"] = digest(t);
}

}  // namespace

BENCHMARK(BM_Reduce)->Args({0, 1})->Args({0, 2})->Args({1, 1})->Args({1, 2})->Unit(benchmark::kMillisecond)
    ->Iterations(1)->UseRealTime();
BENCHMARK(BM_ReduceAndTable)->Args({1, 1})->Args({1, 2})->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_HeuristicTable)
    ->Args({0, 1, 0, 0})->Args({0, 2, 0, 0})->Args({1, 1, 0, 0})->Args({1, 2, 0, 0})
    // cap / radius trade-off (run with --benchmark_filter=HeuristicTable/./2/):
    ->Args({0, 2, 40, 12})->Args({0, 2, 40, 20})->Args({0, 2, 40, 30})->Args({0, 2, 100, 40})
    ->Args({0, 2, 150, 0})->Args({1, 2, 100, 120})->Args({1, 2, 400, 0})
    ->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

BENCHMARK_MAIN();
