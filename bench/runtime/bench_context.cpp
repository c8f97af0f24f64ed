// The runtime as vehicle software sees it (issue 12), with the paper library (G2T_LIBRARY or
// /work/libs/paper.h5; without it the program says so and exits 0) on the paper's three scenarios:
//   1. context: library load and PlanningContext construction (once per process);
//   2. fresh map vs repeated plan: each scenario's map resampled to 0.05, 0.1 and 0.25 m cells with an
//      origin offset (and the original 0.25 m map), planned on a fresh map object (per-map preparation
//      included) and then again on the same map (cached); medians of G2T_CONTEXT_REPS (default 5);
//   3. plans per second with 1 and 2 threads on one context (each thread its own Planners, one per
//      map, repeated plans of the three scenarios with the per-goal caches forgotten), beside the speed-up of a pure compute
//      loop on the same threads (the machine's ceiling), over G2T_CONTEXT_SECONDS (default 2) s each;
//   4. memory: peak RSS after the context, and the RSS a second planning thread adds.
// Output: one markdown table per part on stdout (bench/README.md quotes them).
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "g2t/io/map_loader.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/planner_access.hpp"

using namespace g2t::runtime;

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double envDouble(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atof(v) : fallback;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double rssMb(const char* field) {  // VmRSS or VmHWM of this process, MiB
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field, 0) == 0) return std::atof(line.c_str() + std::string(field).size() + 1) / 1024.0;
  }
  return 0.0;
}

struct Case {
  std::string name;
  OccupancyGrid grid;
  ContinuousState start, goal;
};

/// `map` resampled to cells of `res` m with the origin moved by (ox, oy) m: a fine cell is occupied when
/// its centre lies in an occupied cell of `map` (the same world, drawn on another grid).
OccupancyGrid resample(const OccupancyGrid& map, double res, double ox, double oy) {
  const double x0 = map.originX() + ox, y0 = map.originY() + oy;
  const int w = static_cast<int>((map.width() * map.resolution() - ox) / res);
  const int h = static_cast<int>((map.height() * map.resolution() - oy) / res);
  std::vector<uint8_t> cells(static_cast<std::size_t>(w) * h);
  for (int iy = 0; iy < h; ++iy) {
    for (int ix = 0; ix < w; ++ix) {
      cells[static_cast<std::size_t>(iy) * w + ix] = map.occupiedAt(x0 + (ix + 0.5) * res, y0 + (iy + 0.5) * res);
    }
  }
  return OccupancyGrid(w, h, res, x0, y0, std::move(cells));
}

/// Iterations of a pure compute loop per second on `threads` threads (no memory traffic).
double computeLoopRate(int threads, double seconds) {
  std::atomic<bool> stop{false};
  std::vector<double> counts(threads);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      uint64_t x = 88172645463325252ULL + t, n = 0;
      while (!stop.load(std::memory_order_relaxed)) {
        for (int i = 0; i < 4096; ++i) x = x * 6364136223846793005ULL + 1442695040888963407ULL;
        ++n;
      }
      counts[t] = static_cast<double>(n) + static_cast<double>(x & 1);
    });
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  stop = true;
  for (auto& th : pool) th.join();
  double total = 0;
  for (double c : counts) total += c;
  return total / seconds;
}

/// Plans per second with `threads` planners on `ctx`, each repeating the cases (goal caches forgotten).
double planRate(const PlanningContext& ctx, const std::vector<Case>& cases, int threads, double seconds) {
  std::atomic<bool> stop{false};
  std::vector<double> counts(threads);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      // One planner per map (a planner caches one map), prepared before counting.
      std::vector<std::unique_ptr<Planner>> planners;
      for (const Case& c : cases) {
        planners.push_back(std::make_unique<Planner>(ctx));
        planners.back()->plan(c.grid, c.start, c.goal);
      }
      std::size_t n = 0, i = static_cast<std::size_t>(t);
      const auto t0 = Clock::now();
      while (!stop.load(std::memory_order_relaxed)) {
        const std::size_t k = i++ % cases.size();
        internal::Access::forgetGoalCache(*planners[k]);
        planners[k]->plan(cases[k].grid, cases[k].start, cases[k].goal);
        ++n;
      }
      counts[t] = static_cast<double>(n) / (msSince(t0) / 1e3);
    });
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  stop = true;
  for (auto& th : pool) th.join();
  double total = 0;
  for (double c : counts) total += c;
  return total;
}

}  // namespace

int main() {
  const char* env = std::getenv("G2T_LIBRARY");
  const std::string lib_path = env && *env ? env : "/work/libs/paper.h5";
  if (!std::filesystem::exists(lib_path)) {
    std::printf("bench_context: no library at %s (set G2T_LIBRARY); nothing measured\n", lib_path.c_str());
    return 0;
  }
  const int reps = std::max(1, static_cast<int>(envDouble("G2T_CONTEXT_REPS", 5)));
  const double seconds = envDouble("G2T_CONTEXT_SECONDS", 2.0);

  // 1. Context.
  const auto t_load = Clock::now();
  g2t::runtime::LoadOptions load;
  load.samples_on_demand = true;
  load.heuristic_in_place = true;
  const g2t::schema::Library lib = loadLibrary(lib_path, {}, load);
  const double load_ms = msSince(t_load);
  const auto t_ctx = Clock::now();
  const PlanningContext ctx(lib);
  const double ctx_ms = msSince(t_ctx);
  const double rss_ctx = rssMb("VmRSS:");
  std::printf("## Context (%s)\n\n| step | ms |\n|---|---|\n| library load (samples on demand, heuristic table in place) | %.0f |\n| PlanningContext "
              "(footprint table %s, bound tables %s) | %.0f |\n\n",
              std::filesystem::path(lib_path).filename().c_str(), load_ms,
              ctx.footprintsStored() ? "stored in the library" : "built", ctx.boundsStored() ? "stored" : "built", ctx_ms);
  std::printf("context tables: %.1f MiB; process RSS after the context: %.1f MiB\n\n",
              ctx.memoryBytes() / 1048576.0, rss_ctx);

  std::vector<Case> cases;
  for (const char* name : {"open_area", "reverse_parking", "parking_lot"}) {
    const auto sc = g2t::io::loadScenario(std::string(G2T_SOURCE_DIR) + "/configs/scenarios/" + name + ".scenario.yaml");
    cases.push_back({name, g2t::io::loadMap(sc.map_path), {sc.start.x, sc.start.y, sc.start.heading, sc.start.steering},
                     {sc.goal.x, sc.goal.y, sc.goal.heading, sc.goal.steering}});
  }

  // 2. Fresh map vs repeated plan.
  std::printf("## First plan on a fresh map vs a repeated plan (median of %d, ms)\n\n", reps);
  std::printf("| scenario | map | cells | status | cost | first plan | of it map preparation | repeated plan | difference |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  const struct { double res, ox, oy; } maps[] = {{0.25, 0, 0}, {0.25, 0.1, 0.05}, {0.1, 0.03, 0.07}, {0.05, 0.013, 0.031}};
  Planner planner(ctx);
  for (const Case& c : cases) {
    for (const auto& m : maps) {
      const OccupancyGrid fine = (m.ox == 0 && m.oy == 0) ? c.grid : resample(c.grid, m.res, m.ox, m.oy);
      std::vector<double> first, prep, again;
      PlanResult r;
      for (int k = 0; k < reps; ++k) {
        internal::Access::forgetMapCache(planner);
        const OccupancyGrid fresh = fine;  // a new map object
        auto t0 = Clock::now();
        r = planner.plan(fresh, c.start, c.goal);
        first.push_back(msSince(t0));
        prep.push_back(r.map_prepare_s * 1e3);
        internal::Access::forgetGoalCache(planner);
        t0 = Clock::now();
        planner.plan(fresh, c.start, c.goal);
        again.push_back(msSince(t0));
      }
      std::printf("| %s | %.2f m, origin +(%.3f, %.3f) | %d x %d | %s | %.2f | %.2f | %.2f | %.2f | %.2f |\n",
                  c.name.c_str(), m.res, m.ox, m.oy, fine.width(), fine.height(), toString(r.status),
                  r.status == PlanStatus::kFound ? r.cost : 0.0, median(first), median(prep), median(again),
                  median(first) - median(again));
    }
  }

  // 3. Plans per second on one context.
  const double p1 = planRate(ctx, cases, 1, seconds), p2 = planRate(ctx, cases, 2, seconds);
  const double c1 = computeLoopRate(1, seconds), c2 = computeLoopRate(2, seconds);
  std::printf("\n## Plans per second on one context (%.1f s each; hardware threads: %u)\n\n",
              seconds, std::thread::hardware_concurrency());
  std::printf("| threads | plans/s | speed-up | compute-loop speed-up (ceiling) | scaling vs ceiling |\n|---|---|---|---|---|\n");
  std::printf("| 1 | %.0f | 1.00 | 1.00 | 1.00 |\n", p1);
  std::printf("| 2 | %.0f | %.2f | %.2f | %.2f |\n", p2, p2 / p1, c2 / c1, (p2 / p1) / (c2 / c1));

  // 4. Memory of an extra planning thread: RSS with one planner that has planned everything, then two.
  {
    Planner a(ctx);
    for (const Case& c : cases) a.plan(c.grid, c.start, c.goal);
    const double one = rssMb("VmRSS:");
    double two = 0.0;
    std::thread th([&] {
      Planner b(ctx);
      for (const Case& c : cases) b.plan(c.grid, c.start, c.goal);
      two = rssMb("VmRSS:");
    });
    th.join();
    std::printf("\n## Memory\n\n| | MiB |\n|---|---|\n| RSS, one planner | %.1f |\n| RSS, a second planner on "
                "its own thread | %.1f |\n| added by the second | %.1f |\n| peak RSS of this process | %.1f |\n",
                one, two, two - one, rssMb("VmHWM:"));
  }
  return 0;
}
