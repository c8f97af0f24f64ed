// End-to-end factory benchmark: builds a config's library with 1 worker and with N workers, alternating,
// several times, and beside it measures the machine's own ceiling: the speed-up of a pure compute loop
// (RK4 integration of the model) run in 1 process and in N processes at once. Prints a Markdown section
// (medians, ratios, primitives and OCPs per second, the per-OCP solve-time distribution) and writes a CSV
// (measure,workers,value,unit; one row per figure of the Markdown) that scripts/run_bench.sh folds into
// results/benchmark.csv.
//
//   factory_speedup [--config configs/paper.yaml] [--workers N] [--repeats 3] [--csv results/factory.csv]
//
// --workers defaults to all cores (the "all workers"); --repeats 3 gives a median that one slow
// outlier cannot move (run_bench.sh uses 1 by default: one build pair of the paper library already takes
// minutes).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "g2t/factory/build.hpp"
#include "g2t/model/integrate.hpp"

namespace {
using Clock = std::chrono::steady_clock;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}
double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return 0.0;
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

/// A fixed amount of floating-point work like the factory's: integrate the model for a while.
double computeLoop() {
  const g2t::model::Geometry g;
  g2t::model::State<double> x;
  x << 0, 0, 0, 0, 0, 0.1, 0;
  double acc = 0.0;
  for (int k = 0; k < 40; ++k) {
    x = g2t::model::integrate(g, x, 20.0, 1.0, [](double t) { return 0.05 * std::sin(t); }, 1e-3);
    acc += x(0);
    x(0) = x(1) = 0.0;
  }
  return acc;
}

/// Wall time of `procs` processes each running computeLoop() at once.
double computeWall(int procs) {
  const auto t0 = Clock::now();
  std::vector<pid_t> kids;
  for (int i = 0; i < procs; ++i) {
    const pid_t pid = fork();
    if (pid == 0) {
      volatile double r = computeLoop();
      (void)r;
      _exit(0);
    }
    kids.push_back(pid);
  }
  for (pid_t p : kids) waitpid(p, nullptr, 0);
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string config = std::string(G2T_SOURCE_DIR) + "/configs/paper.yaml";
  std::string csv = "results/factory_speedup.csv";
  int workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), repeats = 3;
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "option %s needs a value\n", a.c_str());
      return 1;
    }
    if (a == "--config") config = argv[i + 1];
    else if (a == "--workers") workers = std::atoi(argv[i + 1]);
    else if (a == "--repeats") repeats = std::atoi(argv[i + 1]);
    else if (a == "--csv") csv = argv[i + 1];
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 1;
    }
  }
  if (workers < 1 || repeats < 1) {
    std::fprintf(stderr, "--workers and --repeats must be >= 1\n");
    return 1;
  }
  const g2t::factory::FactoryConfig cfg = g2t::factory::loadConfig(config);
  std::vector<double> t1, tn, s1, sn, c1, cn, solve_times;
  g2t::factory::BuildReport last;
  for (int r = 0; r < repeats; ++r) {
    for (int w : {1, workers}) {
      g2t::factory::BuildOptions o;
      o.workers = w;
      o.worker_executable = G2T_FACTORY_EXE;
      g2t::factory::BuildReport rep;
      (void)g2t::factory::buildLibrary(cfg, o, &rep);
      (w == 1 ? t1 : tn).push_back(rep.wall_time_s);
      (w == 1 ? s1 : sn).push_back(rep.solve_wall_s);
      if (w == 1) solve_times.insert(solve_times.end(), rep.solve_times_s.begin(), rep.solve_times_s.end());
      last = rep;
      std::fprintf(stderr, "run %d, %d worker(s): %.2f s (solve %.2f s, reduction %.2f s, table %.2f s)\n", r + 1, w,
                   rep.wall_time_s, rep.solve_wall_s, rep.reduction_s, rep.heuristic_s);
    }
    c1.push_back(computeWall(1));
    cn.push_back(computeWall(workers));
  }
  const double b1 = median(t1), bn = median(tn), p1 = median(s1), pn = median(sn);
  const double l1 = median(c1), ln = median(cn) / workers;  // s per compute loop
  const double s_build = b1 / bn, s_solve = p1 / pn, s_compute = l1 / ln;
  const int not_solved = last.ocps - last.solved;
  const double st_med = 1e3 * median(solve_times), st_p90 = 1e3 * percentile(solve_times, 0.9),
               st_max = 1e3 * percentile(solve_times, 1.0);
  std::printf("## Factory: %s (%d OCPs, %d primitives; solved %d, not solved %d, rejected %d)\n\n", config.c_str(),
              last.ocps, last.primitives, last.solved, not_solved, last.rejected);
  std::printf("| measure | 1 worker | %d workers | speed-up |\n| --- | ---: | ---: | ---: |\n", workers);
  std::printf("| primitives: pose + solve + verify + assemble, median of %d (s) | %.2f | %.2f | %.2fx |\n", repeats, p1, pn, s_solve);
  std::printf("| whole build incl. reduction and heuristic table, median of %d (s) | %.2f | %.2f | %.2fx |\n", repeats, b1, bn, s_build);
  std::printf("| pure compute loop, same machine: the ceiling (s per loop) | %.2f | %.2f | %.2fx |\n", l1, ln, s_compute);
  std::printf("| primitives per second (solve phase) | %.0f | %.0f | |\n", last.primitives / p1, last.primitives / pn);
  std::printf("| OCPs per second (solve phase) | %.1f | %.1f | |\n\n", last.ocps / p1, last.ocps / pn);
  std::printf("Solve time per OCP (1 worker, all runs, n = %zu): median %.1f ms, 90th percentile %.1f ms, max %.1f ms\n",
              solve_times.size(), st_med, st_p90, st_max);

  const std::filesystem::path dir = std::filesystem::path(csv).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  std::ofstream out(csv);
  const std::string w = std::to_string(workers);
  auto row = [&out](const char* measure, const std::string& workers_col, double value, const char* unit) {
    out << measure << ',' << workers_col << ',' << value << ',' << unit << '\n';
  };
  out << "measure,workers,value,unit\n";
  row("ocps", "", last.ocps, "count");
  row("primitives", "", last.primitives, "count");
  row("solved", "", last.solved, "count");
  row("not_solved", "", not_solved, "count");
  row("rejected", "", last.rejected, "count");
  row("repeats", "", repeats, "count");
  row("solve_phase", "1", p1, "s");
  row("solve_phase", w, pn, "s");
  row("build", "1", b1, "s");
  row("build", w, bn, "s");
  row("compute_loop", "1", l1, "s");
  row("compute_loop", w, ln, "s");
  row("speedup_solve_phase", w, s_solve, "x");
  row("speedup_build", w, s_build, "x");
  row("speedup_compute_loop", w, s_compute, "x");
  row("primitives_per_s", "1", last.primitives / p1, "1/s");
  row("primitives_per_s", w, last.primitives / pn, "1/s");
  row("ocps_per_s", "1", last.ocps / p1, "1/s");
  row("ocps_per_s", w, last.ocps / pn, "1/s");
  row("solve_time_median", "1", st_med, "ms");
  row("solve_time_p90", "1", st_p90, "ms");
  row("solve_time_max", "1", st_max, "ms");
  return 0;
}
