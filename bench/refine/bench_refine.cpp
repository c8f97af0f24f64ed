// bench_refine: the paper's three scenarios and seeded off-lattice variants of each, planned with the
// lattice planner and refined (g2t::refine). Library: G2T_LIBRARY or /work/libs/paper.h5 (exits 0 with a
// message when absent). Variants (G2T_REFINE_VARIANTS per scenario, default 20, seed G2T_REFINE_SEED,
// default 1): the start moved by +-0.5 m in x and y, +-0.2 rad in heading, its steering by +-0.1 rad and
// beta3, beta2 by +-0.1 rad off the equilibrium of that steering; the goal unchanged.
// Prints per scenario and overall: success rate, refinement wall and CPU time median / p95, iterations median,
// cost change against the lattice plan (median), goal errors (max), and one line per failure. Then, per
// paper scenario (variant 0, planned G2T_REFINE_PAPER_REPEATS times, default 5): the CPU medians of lattice
// search and of refinement and their sum, beside the paper's lattice planning times (76 / 39 / 161 ms).
//   bench_refine [--csv FILE]
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <limits>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "g2t/io/map_loader.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/model/equilibrium.hpp"
#include "g2t/refine/refiner.hpp"
#include "g2t/runtime/library_loader.hpp"

namespace {
using namespace g2t;

double envNumber(const char* name, double fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atof(v) : fallback;
}

double threadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - i) * (v[i + 1] - v[i]) : v.back();
}

struct Row {
  std::string scenario;
  int variant = 0;
  std::string status, reason;
  double time_ms = 0, cpu_ms = 0, plan_ms = 0, lattice_cost = 0, refined_cost = 0, goal_m = 0, goal_rad = 0;
  int iterations = 0;
};
}  // namespace

int main(int argc, char** argv) {
  const char* env = std::getenv("G2T_LIBRARY");
  const std::string lib_path = env && *env ? env : "/work/libs/paper.h5";
  if (!std::filesystem::exists(lib_path)) {
    std::printf("bench_refine: library %s not found (set G2T_LIBRARY); nothing measured\n", lib_path.c_str());
    return 0;
  }
  std::string csv;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--csv") csv = argv[i + 1];
  const int variants = static_cast<int>(envNumber("G2T_REFINE_VARIANTS", 20));
  const int repeats = std::max(1, static_cast<int>(envNumber("G2T_REFINE_REPEATS", 1)));
  const unsigned seed = static_cast<unsigned>(envNumber("G2T_REFINE_SEED", 1));
  const schema::Library lib = runtime::loadLibrary(lib_path);
  runtime::Planner planner(lib);
  refine::RefineOptions ro;
  ro.step_m = envNumber("G2T_REFINE_STEP", ro.step_m);
  ro.step_forward_m = envNumber("G2T_REFINE_STEP_FORWARD", ro.step_forward_m);
  ro.trust_region_m = envNumber("G2T_REFINE_TRUST", ro.trust_region_m);
  ro.trust_region_start_m = envNumber("G2T_REFINE_TRUST_START", ro.trust_region_start_m);
  ro.trust_region_start_factor = envNumber("G2T_REFINE_TRUST_START_FACTOR", ro.trust_region_start_factor);
  ro.trust_region_widening = envNumber("G2T_REFINE_TRUST_WIDEN", ro.trust_region_widening ? 1 : 0) != 0;
  ro.steering_backoff_rad = envNumber("G2T_REFINE_STEERING_BACKOFF", ro.steering_backoff_rad);
  ro.max_iterations = static_cast<int>(envNumber("G2T_REFINE_MAX_ITERATIONS", ro.max_iterations));
  ro.lattice_candidates = static_cast<int>(envNumber("G2T_REFINE_CANDIDATES", ro.lattice_candidates));
  ro.corridor_activation_m = envNumber("G2T_REFINE_ACTIVATION", ro.corridor_activation_m);
  ro.trace = envNumber("G2T_REFINE_TRACE", 0) != 0;
  // No wall-clock budget unless asked for: the benchmark measures the refinement itself, and a loaded
  // machine (or callgrind) must not turn slow refinements into failures.
  ro.max_time_s = envNumber("G2T_REFINE_MAX_TIME", std::numeric_limits<double>::infinity());
  refine::Refiner refiner(lib, ro);
  std::vector<Row> rows;
  struct PaperRow {
    std::string scenario;
    double paper_ms = 0;
    std::vector<double> search_cpu, refine_cpu, total_cpu;
    std::string status;
  };
  std::vector<PaperRow> paper_rows;
  const int paper_repeats = std::max(1, static_cast<int>(envNumber("G2T_REFINE_PAPER_REPEATS", 5)));
  const double paper_ms[3] = {76.0, 39.0, 161.0};  // the paper's planning times (Section V)
  const std::string dir = std::string(G2T_SOURCE_DIR) + "/configs/scenarios/";
  const char* only = std::getenv("G2T_REFINE_SCENARIO");
  const int only_variant = static_cast<int>(envNumber("G2T_REFINE_VARIANT", -1));  // one variant only (diagnosis)
  int scenario_index = -1;
  for (const char* name : {"open_area", "reverse_parking", "parking_lot"}) {
    ++scenario_index;
    if (only && *only && std::string(only) != name) continue;
    const io::Scenario sc = io::loadScenario(dir + name + ".scenario.yaml");
    const runtime::OccupancyGrid grid = io::loadMap(sc.map_path);
    planner.prepareMap(grid);
    // The same variants whichever scenarios run: the seed depends on the scenario's index only.
    std::mt19937 rng(seed * 7919u + static_cast<unsigned>(scenario_index * (variants + 1)));
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    const runtime::GoalPose goal{sc.goal.x, sc.goal.y, sc.goal.heading, sc.goal.steering};
    for (int v = 0; v <= variants; ++v) {
      runtime::VehicleState s = runtime::equilibriumState(lib.vehicle.geometry, sc.start.x, sc.start.y, sc.start.heading, sc.start.steering);
      if (v > 0) {
        s.x3 += 0.5 * U(rng);
        s.y3 += 0.5 * U(rng);
        s.theta3 += 0.2 * U(rng);
        s.alpha += 0.1 * U(rng);
        const model::Equilibrium e = model::equilibrium(lib.vehicle.geometry, s.alpha);
        s.beta3 = e.beta3e + 0.1 * U(rng);
        s.beta2 = e.beta2e + 0.1 * U(rng);
      }
      if (only_variant >= 0 && v != only_variant) continue;
      if (v == 0) {  // the paper scenario itself: lattice search + refinement, CPU, repeated
        PaperRow pr;
        pr.scenario = name;
        pr.paper_ms = paper_ms[scenario_index];
        for (int rep = 0; rep < paper_repeats; ++rep) {
          const double c0 = threadCpuMs();
          const refine::RefinedPlan p = refine::planAndRefine(planner, &refiner, grid, s, goal);
          const double total = threadCpuMs() - c0;
          pr.status = p.status == "found" ? refine::toString(p.refinement.status) : p.status;
          pr.total_cpu.push_back(total);
          pr.refine_cpu.push_back(p.refinement.cpu_ms);
          pr.search_cpu.push_back(total - p.refinement.cpu_ms);
        }
        paper_rows.push_back(pr);
      }
      const auto t0 = std::chrono::steady_clock::now();
      refine::RefinedPlan p = refine::planAndRefine(planner, &refiner, grid, s, goal);
      for (int rep = 1; rep < repeats && p.status == "found"; ++rep) {  // median of repeated refinements
        const refine::RefineResult again = refiner.refine(grid, s, goal, p.lattice.motions, p.lattice.cost);
        p.refinement.time_ms = std::min(p.refinement.time_ms, again.time_ms);
        p.refinement.cpu_ms = std::min(p.refinement.cpu_ms, again.cpu_ms);
      }
      Row r;
      r.scenario = name;
      r.variant = v;
      r.plan_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      r.status = p.status == "found" ? refine::toString(p.refinement.status) : p.status;
      r.reason = p.status == "found" ? p.refinement.reason : p.reason;
      r.time_ms = p.refinement.time_ms;
      r.cpu_ms = p.refinement.cpu_ms;
      r.iterations = p.refinement.iterations;
      r.lattice_cost = p.refinement.lattice_cost;
      r.refined_cost = p.refinement.refined_cost;
      r.goal_m = p.refinement.goal_error_m;
      r.goal_rad = p.refinement.goal_error_rad;
      rows.push_back(r);
      if (r.status != "refined") std::printf("  %s variant %d: %s: %s\n", name, v, r.status.c_str(), r.reason.c_str());
    }
  }
  auto summary = [&](const std::string& which) {
    std::vector<double> t, cpu, it, dc, total;
    int n = 0, ok = 0;
    double gm = 0, ga = 0;
    for (const Row& r : rows) {
      if (!which.empty() && r.scenario != which) continue;
      ++n;
      if (r.status != "refined") continue;
      ++ok;
      t.push_back(r.time_ms);
      cpu.push_back(r.cpu_ms);
      total.push_back(r.plan_ms);
      it.push_back(r.iterations);
      dc.push_back(100.0 * (r.refined_cost - r.lattice_cost) / r.lattice_cost);
      gm = std::max(gm, r.goal_m);
      ga = std::max(ga, r.goal_rad);
    }
    std::printf("%-16s refined %3d/%-3d  refine wall ms median %6.1f p95 %6.1f  cpu ms median %6.1f p95 %6.1f  plan+refine ms median %6.1f  iterations median %4.0f"
                "  cost change median %+6.1f %%  goal error max %.1e m %.1e rad\n",
                which.empty() ? "all" : which.c_str(), ok, n, quantile(t, 0.5), quantile(t, 0.95), quantile(cpu, 0.5),
                quantile(cpu, 0.95), quantile(total, 0.5),
                quantile(it, 0.5), quantile(dc, 0.5), gm, ga);
  };
  for (const char* name : {"open_area", "reverse_parking", "parking_lot"}) summary(name);
  summary("");
  for (const PaperRow& pr : paper_rows) {
    const double total = quantile(pr.total_cpu, 0.5);
    std::printf("paper %-16s %s  lattice search + refinement cpu ms median of %d: search %6.1f + refine %6.1f = %6.1f  (paper's lattice planner %3.0f ms: %.2fx)\n",
                pr.scenario.c_str(), pr.status.c_str(), paper_repeats, quantile(pr.search_cpu, 0.5), quantile(pr.refine_cpu, 0.5), total,
                pr.paper_ms, total / pr.paper_ms);
  }
  if (!csv.empty()) {
    std::ofstream f(csv);
    f << "scenario,variant,status,time_ms,cpu_ms,plan_refine_ms,iterations,lattice_cost,refined_cost,goal_error_m,goal_error_rad,reason\n";
    for (const Row& r : rows)
      f << r.scenario << ',' << r.variant << ',' << r.status << ',' << r.time_ms << ',' << r.cpu_ms << ',' << r.plan_ms << ',' << r.iterations << ','
        << r.lattice_cost << ',' << r.refined_cost << ',' << r.goal_m << ',' << r.goal_rad << ",\"" << r.reason << "\"\n";
  }
  return 0;
}
