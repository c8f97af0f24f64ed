// The heuristic table (HLUT) of a library file rebuilt from its own primitives (reduced_away flags as
// stored) with the file's radius and cost cap, timed, and compared bit for bit with the table the file
// holds: the check that a faster build still stores the same values.
// Usage: bench_heuristic_table [LIB.h5 (default /work/libs/paper.h5)] [--threads N (0 = all cores)]
//        [--repeats R] [--cap C (m, <= the file's cap: build with C and compare with the stored table clipped
//        at C)]   prints the median wall and CPU time (all threads) and the number of entries that
//        differ (exit 1 if any).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <iostream>
#include <string>
#include <vector>

#include "g2t/factory/heuristic_table.hpp"
#include "g2t/schema/library_io.hpp"

int main(int argc, char** argv) {
  std::string path = "/work/libs/paper.h5";
  int threads = 0, repeats = 1;
  double cap = 0.0;  // 0: the file's own cap
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (a == "--cap" && i + 1 < argc) {
      cap = std::atof(argv[++i]);
    } else if (a == "--repeats" && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (!a.empty() && a[0] != '-') {
      path = a;
    } else {
      std::cerr << "usage: bench_heuristic_table [LIB.h5] [--threads N] [--repeats R] [--cap C]\n";
      return 2;
    }
  }
  g2t::schema::ReadOptions opt;
  opt.load_trajectories = false;
  opt.load_ocps = false;
  const g2t::schema::Library lib = g2t::schema::readLibrary(path, opt);
  if (!lib.heuristic) {
    std::cerr << path << ": the library has no heuristic table to compare with\n";
    return 1;
  }
  // A lower cap C' <= C: min(true, C') = min(min(true, C), C'), and rounding to float is monotone, so the
  // table built with C' must equal the stored one clipped at float(C') bit for bit.
  g2t::schema::HeuristicTable want = *lib.heuristic;
  if (cap > 0.0) {
    if (!(cap <= want.cost_cap_m)) {
      std::cerr << "--cap " << cap << " exceeds the file's cap " << want.cost_cap_m << ": no reference to compare with\n";
      return 2;
    }
    want.cost_cap_m = cap;
    for (float& v : want.cost) v = std::min(v, static_cast<float>(cap));
  }
  const double radius_m = want.radius_cells * lib.lattice.resolution_m;
  std::vector<double> secs, cpu;
  g2t::schema::HeuristicTable got;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    got = g2t::factory::buildHeuristicTable(lib, radius_m, threads, want.cost_cap_m);
    secs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    cpu.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
  }
  std::sort(secs.begin(), secs.end());
  std::sort(cpu.begin(), cpu.end());
  std::size_t differ = 0;
  float worst = 0.0f;
  if (got.cost.size() != want.cost.size()) {
    differ = std::max(got.cost.size(), want.cost.size());
  } else {
    for (std::size_t i = 0; i < got.cost.size(); ++i) {
      if (std::memcmp(&got.cost[i], &want.cost[i], sizeof(float)) != 0) {
        ++differ;
        worst = std::max(worst, std::abs(got.cost[i] - want.cost[i]));
      }
    }
  }
  std::cout << "table " << path << ": R = " << want.radius_cells << " cells, C = " << want.cost_cap_m << " m, "
            << got.start_heading.size() << " slabs, threads " << threads << ": median " << secs[secs.size() / 2]
            << " s wall of " << repeats << " (min " << secs.front() << ", max " << secs.back() << "), median CPU "
            << cpu[cpu.size() / 2] << " s; entries differing "
            << differ << " of " << want.cost.size() << " (max |diff| " << worst << ")\n";
  return differ == 0 ? 0 : 1;
}
