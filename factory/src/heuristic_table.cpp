// buildHeuristicTable(): one capped free-space Dijkstra per canonical start class (see heuristic_table.hpp).
#include "g2t/factory/heuristic_table.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <mutex>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <sys/mman.h>

#include "g2t/model/lattice.hpp"
#include "g2t/model/thread_count.hpp"
#include "symmetry_closure.hpp"
#include "workspace_pool.hpp"

namespace g2t::factory {
namespace {

using schema::Library;
using schema::Primitive;

struct Motion {
  int32_t dx, dy;
  int32_t end;   // end heading * A + end alpha
  int8_t dir;    // +1 / -1
  double cost;
  // In the per-(region, start, last direction) lists: cost + switch cost + a lower bound, over the
  // region's cells p, of the change of the straight-line bound back(p + d) - back(p) (back is convex:
  // back(p + d) >= back(p) + <n, d> / per_metre for its gradient n at p, and n is known per region - see
  // regionOf()). So a motion cannot survive the pruning unless g + back(p) + slack <= C; the lists are
  // sorted by slack, so the scan of a state's motions stops at the first one that fails this.
  double slack = 0.0;
  // Filled in the per-(region, start, last direction) lists: cost + switch cost from that last direction,
  // the end state * 2 + direction bit, and dy * Wb + dx (the displacement in the distance arrays).
  double step = 0.0;
  int32_t state = 0;
  int32_t cell_offset = 0;
};

// Regions of cells by the gradient n of the distance to the window: 0 inside (back = 0, bound 0);
// 1..4 beside a side (n = +x, -x, +y, -y); then per corner quadrant kSectors sectors of the angle of n.
constexpr int kSectors = 4;
constexpr int kRegions = 5 + 4 * kSectors;
int regionOf(int x, int y, int R) {
  const int ex = std::abs(x) - R, ey = std::abs(y) - R;
  if (ex <= 0 && ey <= 0) return 0;
  if (ey <= 0) return x > 0 ? 1 : 2;
  if (ex <= 0) return y > 0 ? 3 : 4;
  const int q = (x > 0 ? 0 : 1) + (y > 0 ? 0 : 2);
  const double phi = std::atan2(static_cast<double>(ey), static_cast<double>(ex));  // (0, pi/2)
  const int k = std::min(kSectors - 1, static_cast<int>(phi / (0.5 * M_PI / kSectors)));
  return 5 + q * kSectors + k;
}
// A lower bound on <n, d> over the gradients n of region r (cells; 0 inside the window).
double lowerDot(int r, int dx, int dy) {
  if (r == 0) return 0.0;
  if (r <= 4) {
    const int v[5] = {0, dx, -dx, dy, -dy};
    return v[r];
  }
  const int q = (r - 5) / kSectors, k = (r - 5) % kSectors;
  const double sx = (q & 1) ? -1.0 : 1.0, sy = (q & 2) ? -1.0 : 1.0;
  // n = (sx cos phi, sy sin phi), phi in the sector: <n, d> = cos(phi) sx dx + sin(phi) sy dy, whose minimum
  // over an arc shorter than pi is at an end unless the direction opposite to d lies inside.
  const double a = sx * dx, b = sy * dy, w = 0.5 * M_PI / kSectors;
  const double lo = k * w, hi = (k + 1) * w;
  double m = std::min(a * std::cos(lo) + b * std::sin(lo), a * std::cos(hi) + b * std::sin(hi));
  double opp = std::atan2(-b, -a);  // angle (in the (cos, sin) frame) of -d
  if (opp < 0) opp += 2.0 * M_PI;
  if (opp >= lo && opp <= hi) m = -std::hypot(a, b);
  return m - 1e-9 * (1.0 + std::abs(a) + std::abs(b));
}

// What every slab's Dijkstra shares: the array extent and the lower bounds used for pruning.
//
// Pruning (keeps every entry exact): a state reached at cost g is dropped when g + lb > C, lb a lower bound
// on the cost from it back into the window. lb is the maximum of
//  - the straight-line bound: min(1, backward_factor) times the distance from its cell to the window;
//  - four 1-D bounds, one per side of the window: the exact cheapest cost of reducing the excess beyond
//    that side (e.g. x - R for x > R) to <= 0 from the state's (heading, alpha, last direction), over the
//    same primitives with only their displacement across that side kept (a relaxation: every path into
//    the window has such a projection). Unlike the straight line it charges heading the wrong way: a state
//    facing away must turn or switch direction first.
// A state dropped this way lies on no path of cost <= C into the window, so no entry changes.
struct SlabShared {
  int R = 0, B = 0, Wb = 0, HA = 0, E = 0;
  double cap = 0, min_cost = 0, sw = 0;
  double slack_margin = 0;      // absorbs rounding in the test of Motion::slack
  std::vector<double> back_of;  // straight-line bound per cell of the (2B + 1)^2 array
  std::vector<uint8_t> region_of;  // per cell: see regionOf()
  std::vector<std::vector<Motion>> lists;  // per (region * HA + start) * 2 + last direction bit
  // side_lb[side][(e - 1) * 2HA + ha * 2 + dbit], e = 1..E excess cells; side 0: x > R, 1: x < -R,
  // 2: y > R, 3: y < -R.
  std::vector<double> side_lb[4];
};

// The exact 1-D cost of reducing the excess to <= 0 (see SlabShared), by a Dijkstra backwards from the
// target over nodes (excess 1..E, heading * A + alpha, last direction); excesses beyond E are clamped to E,
// which can only lower the result (the cost is non-decreasing in the excess).
std::vector<double> sideBound(const std::vector<std::vector<Motion>>& by_start, int HA, int E, double sw, int side) {
  const int S = 2 * HA;
  const std::size_t N = static_cast<std::size_t>(E) * S;
  std::vector<double> dist(N, std::numeric_limits<double>::infinity());
  if (E <= 0) return dist;
  auto proj = [&](const Motion& mo) {
    switch (side) {
      case 0: return mo.dx;
      case 1: return -mo.dx;
      case 2: return mo.dy;
      default: return -mo.dy;
    }
  };
  // Reverse edges in CSR form.
  std::vector<uint32_t> deg(N + 1, 0);
  for (int e = 1; e <= E; ++e) {
    for (int st = 0; st < S; ++st) {
      const int last = (st & 1) ? 1 : -1;
      const std::size_t u = static_cast<std::size_t>(e - 1) * S + st;
      for (const Motion& mo : by_start[st >> 1]) {
        const int ne = e + proj(mo);
        const double c = mo.cost + (mo.dir != last ? sw : 0.0);
        if (ne <= 0) {
          dist[u] = std::min(dist[u], c);
          continue;
        }
        ++deg[static_cast<std::size_t>(std::min(ne, E) - 1) * S + mo.end * 2 + (mo.dir > 0 ? 1 : 0) + 1];
      }
    }
  }
  for (std::size_t v = 0; v < N; ++v) deg[v + 1] += deg[v];
  std::vector<std::pair<uint32_t, double>> rev(deg[N]);
  {
    std::vector<uint32_t> fill(deg.begin(), deg.end() - 1);
    for (int e = 1; e <= E; ++e) {
      for (int st = 0; st < S; ++st) {
        const int last = (st & 1) ? 1 : -1;
        const uint32_t u = static_cast<uint32_t>(static_cast<std::size_t>(e - 1) * S + st);
        for (const Motion& mo : by_start[st >> 1]) {
          const int ne = e + proj(mo);
          if (ne <= 0) continue;
          const std::size_t v = static_cast<std::size_t>(std::min(ne, E) - 1) * S + mo.end * 2 + (mo.dir > 0 ? 1 : 0);
          rev[fill[v]++] = {u, mo.cost + (mo.dir != last ? sw : 0.0)};
        }
      }
    }
  }
  using QE = std::pair<double, uint32_t>;
  std::priority_queue<QE, std::vector<QE>, std::greater<QE>> open;
  for (uint32_t u = 0; u < N; ++u) {
    if (std::isfinite(dist[u])) open.emplace(dist[u], u);
  }
  while (!open.empty()) {
    const auto [d, v] = open.top();
    open.pop();
    if (d > dist[v]) continue;
    for (uint32_t k = deg[v]; k < deg[v + 1]; ++k) {
      const auto [u, c] = rev[k];
      if (d + c < dist[u]) {
        dist[u] = d + c;
        open.emplace(dist[u], u);
      }
    }
  }
  for (double& d : dist) d *= 1.0 - 1e-9;  // margin for the rounding of the sums
  return dist;
}

// A fixed-size array of trivially copyable T in anonymous memory that the kernel is asked to back with
// transparent huge pages (madvise; a no-op where they are off). The slab arrays are ~100-300 MB read at
// random: with 4 KiB pages nearly every relaxation also missed the TLB (a nested page walk on a VM).
template <class T>
class HugePageArray {
 public:
  HugePageArray() = default;
  HugePageArray(const HugePageArray& o) { *this = o; }
  HugePageArray& operator=(const HugePageArray& o) {
    if (this != &o) {
      allocate(o.n_);
      std::copy(o.data_, o.data_ + o.n_, data_);
    }
    return *this;
  }
  ~HugePageArray() { release(); }
  // Resizes to n elements, each set to v.
  void assign(std::size_t n, T v) {
    allocate(n);
    std::fill(data_, data_ + n_, v);
  }
  std::size_t size() const { return n_; }
  T* data() { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }

 private:
  static constexpr std::size_t kHuge = std::size_t{2} << 20;
  void allocate(std::size_t n) {
    if (n != n_) {
      release();
      bytes_ = (n * sizeof(T) + kHuge - 1) / kHuge * kHuge;
      if (bytes_ == 0) return;
      // One huge page more than needed, so that the array can start on a huge-page boundary.
      void* p = mmap(nullptr, bytes_ + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
      base_ = p;
      char* aligned = static_cast<char*>(p) + (kHuge - reinterpret_cast<std::uintptr_t>(p) % kHuge) % kHuge;
#ifdef MADV_HUGEPAGE
      madvise(aligned, bytes_, MADV_HUGEPAGE);
#endif
      data_ = reinterpret_cast<T*>(aligned);
      n_ = n;
    }
  }
  void release() {
    if (base_) munmap(base_, bytes_ + kHuge);
    base_ = nullptr;
    data_ = nullptr;
    n_ = bytes_ = 0;
  }
  void* base_ = nullptr;
  T* data_ = nullptr;
  std::size_t n_ = 0, bytes_ = 0;
};

// Per-thread arrays, reused across slabs and reset through the list of touched states.
struct Workspace {
  HugePageArray<double> dist;
  HugePageArray<uint64_t> done;  // one bit per state: expanded (64x denser than the distances)
  std::vector<uint32_t> touched;
  std::vector<std::vector<uint32_t>> bucket;
  std::vector<uint32_t> scratch;  // for radixSort
};

// Sorts v ascending: two counting passes over 16-bit digits (stable), through `scratch`. For the
// ~10^4-10^5 state ids of a bucket this is several times cheaper than a comparison sort.
void radixSort(std::vector<uint32_t>& v, std::vector<uint32_t>& scratch) {
  if (v.size() < 4096) {  // below this the two 2^16 count passes cost more than they save
    std::sort(v.begin(), v.end());
    return;
  }
  scratch.resize(v.size());
  std::vector<uint32_t> count(1u << 16);
  for (int shift : {0, 16}) {
    std::fill(count.begin(), count.end(), 0u);
    for (const uint32_t x : v) ++count[(x >> shift) & 0xffffu];
    uint32_t sum = 0;
    for (uint32_t& c : count) {
      const uint32_t k = c;
      c = sum;
      sum += k;
    }
    for (const uint32_t x : v) scratch[count[(x >> shift) & 0xffffu]++] = x;
    v.swap(scratch);
  }
}

// The Dijkstra of one slab capped at `cap` (<= sh.cap), written into `out` (H * A * W * W floats, [end
// state][dy][dx]) as min(cost, cap). Returns the largest value written.
//
// Memory layout: state id = (end state * 2 + direction bit) * cells + cell, i.e. one (2B + 1)^2 plane of
// distances per (heading, alpha, last direction). Each bucket is sorted before it is expanded, so its states
// come plane by plane, cell by cell: one motion's targets from neighbouring cells lie in one plane a few
// bytes apart, and the ~100 motions' target lines stay in cache from one state to the next. (With the
// state innermost every relaxation touched a new cache line of a ~160 MB array.) The order within a bucket
// does not change the result: its states never improve each other, and a minimum does not depend on the
// order of its terms.
constexpr std::size_t kPrefetchAhead = 3;  // states; see the prefetch in fillSlab
double fillSlab(const SlabShared& sh, int start, double cap, Workspace& ws, float* out) {
  const int HA = sh.HA, R = sh.R, B = sh.B, Wb = sh.Wb, S = 2 * HA;
  const double unset = sh.cap * 2 + 1.0;
  const std::size_t cells = static_cast<std::size_t>(Wb) * Wb;
  const std::size_t n = cells * S;
  if (ws.dist.size() != n) {
    ws.dist.assign(n, unset);
    ws.done.assign((n + 63) / 64, 0);
  }
  HugePageArray<double>& dist = ws.dist;
  HugePageArray<uint64_t>& done = ws.done;
  auto isDone = [&](uint32_t u) { return (done[u >> 6] >> (u & 63)) & 1u; };
  // Buckets of width w < every edge cost: a bucket's states never improve each other (Dial/radix-style),
  // so expanding them in any order is exact. The margin absorbs rounding in floor(d / w).
  const double w = sh.min_cost * (1.0 - 1e-9);
  ws.bucket.resize(static_cast<std::size_t>(std::floor(cap / w)) + 2);
  auto& bucket = ws.bucket;
  auto index = [&](int x, int y, int st) {
    return static_cast<uint32_t>(static_cast<std::size_t>(st) * cells + static_cast<std::size_t>(y + B) * Wb + (x + B));
  };
  const double* side0 = sh.side_lb[0].data() - S;  // indexed by e * S + state, e >= 1
  const double* side1 = sh.side_lb[1].data() - S;
  const double* side2 = sh.side_lb[2].data() - S;
  const double* side3 = sh.side_lb[3].data() - S;
  for (int dbit = 0; dbit < 2; ++dbit) {  // no previous direction: either first direction is free
    const uint32_t s = index(0, 0, start * 2 + dbit);
    dist[s] = 0.0;
    ws.touched.push_back(s);
    bucket[0].push_back(s);
  }
  // The effective cap: `cap` until every entry (window cell, end state) has a tentative cost, then the
  // largest tentative entry U, re-taken every kRescanBuckets buckets. U bounds every final entry, so a
  // state with g + lb > U lies on no optimal path to any entry and is pruned like one above the cap.
  double limit = cap;
  const std::size_t W = 2 * static_cast<std::size_t>(R) + 1;
  long long pending = static_cast<long long>(W * W) * HA - 1;  // entries without a tentative cost; the start has one
  auto largestTentative = [&] {
    double u = 0.0;
    for (int st = 0; st < S; st += 2) {
      const double* d0 = dist.data() + static_cast<std::size_t>(st) * cells;
      const double* d1 = d0 + cells;
      for (int y = -R; y <= R; ++y) {
        const std::size_t row = static_cast<std::size_t>(y + B) * Wb + static_cast<std::size_t>(B - R);
        for (std::size_t k = row; k < row + W; ++k) u = std::max(u, std::min(d0[k], d1[k]));
      }
    }
    return u;
  };
  constexpr std::size_t kRescanBuckets = 4;
  std::size_t b = 0;
  for (; b < bucket.size(); ++b) {
    if (pending == 0 && b % kRescanBuckets == 0) limit = std::min(limit, largestTentative());
    if (static_cast<double>(b) * w > limit) break;  // every later state costs more than any entry
    std::vector<uint32_t>& cur = bucket[b];
    radixSort(cur, ws.scratch);
    for (std::size_t i = 0; i < cur.size(); ++i) {
      const uint32_t s = cur[i];
      if (isDone(s)) continue;
      done[s >> 6] |= uint64_t{1} << (s & 63);
      const double g = dist[s];
      const int st0 = static_cast<int>(s / cells);
      // Dominated by the same (cell, end state) with the other last direction: from there every motion
      // costs at most sw more (the switch), so when dist[o] + sw < g every relaxation from s loses to
      // the one from o (o is expanded, or will be, with at most dist[o]: its bucket is not later), and
      // (cell, end state)'s entry is min(dist[o], g) = dist[o]. The margin keeps this true after rounding.
      if (dist[(st0 & 1) ? s - cells : s + cells] + sh.sw < g * (1.0 - 1e-12) - 1e-12) continue;
      const std::size_t cell = s - static_cast<std::size_t>(st0) * cells;
      const int x = static_cast<int>(cell % Wb) - B, y = static_cast<int>(cell / Wb) - B;
      const double reach = limit - g - sh.back_of[cell] + sh.slack_margin;
      const uint8_t region = sh.region_of[cell];
      // Prefetch: a state a few places ahead in this sorted bucket usually lies in the same plane and
      // region, so it relaxes the same motions to targets shifted by the difference of the two cells.
      std::ptrdiff_t ahead = 0;
      if (i + kPrefetchAhead < cur.size()) {
        const uint32_t a = cur[i + kPrefetchAhead];
        if (a / cells == static_cast<uint32_t>(st0) && sh.region_of[a - st0 * cells] == region) ahead = static_cast<std::ptrdiff_t>(a) - s;
      }
      // As an integer: the address of a target beyond the array's edge (skipped below) is only prefetched.
      const std::uintptr_t pf = reinterpret_cast<std::uintptr_t>(dist.data() + cell) + ahead * sizeof(double);
      for (const Motion& mo : sh.lists[static_cast<std::size_t>(region) * S + st0]) {
        if (mo.slack > reach) break;
        if (ahead) {
          __builtin_prefetch(reinterpret_cast<const void*>(
              pf + static_cast<std::uintptr_t>(static_cast<std::ptrdiff_t>(mo.state) * static_cast<std::ptrdiff_t>(cells) + mo.cell_offset) * sizeof(double)));
        }
        const int nx = x + mo.dx, ny = y + mo.dy;
        if (std::abs(nx) > B || std::abs(ny) > B) continue;
        const double ng = g + mo.step;
        if (ng > limit) continue;
        const std::size_t tcell = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(cell) + mo.cell_offset);
        double lb = sh.back_of[tcell];
        if (ng + lb > limit) continue;
        const int st = mo.state;
        if (nx > R) {
          lb = std::max(lb, side0[(nx - R) * S + st]);
        } else if (nx < -R) {
          lb = std::max(lb, side1[(-R - nx) * S + st]);
        }
        if (ny > R) {
          lb = std::max(lb, side2[(ny - R) * S + st]);
        } else if (ny < -R) {
          lb = std::max(lb, side3[(-R - ny) * S + st]);
        }
        if (ng + lb > limit) continue;
        const uint32_t t = static_cast<uint32_t>(static_cast<std::size_t>(st) * cells + tcell);
        // An expanded target cannot improve (its cost is final and below ng); its bit is likelier cached.
        if (isDone(t) || ng >= dist[t]) continue;
        if (dist[t] == unset) {
          ws.touched.push_back(t);
          // A new entry when the other direction bit of (cell, end state) has no cost yet either.
          if (std::abs(nx) <= R && std::abs(ny) <= R && dist[(st & 1) ? t - cells : t + cells] == unset) --pending;
        }
        dist[t] = ng;
        bucket[static_cast<std::size_t>(std::floor(ng / w))].push_back(t);
      }
    }
    cur.clear();
  }
  for (; b < bucket.size(); ++b) bucket[b].clear();
  // Layout of one slab (schema::HeuristicTable::index): [end state][dy][dx].
  double largest = 0.0;
  for (int h = 0; h < HA; ++h) {
    float* plane = out + static_cast<std::size_t>(h) * W * W;
    for (int y = -R; y <= R; ++y) {
      for (int x = -R; x <= R; ++x) {
        const double d = std::min({dist[index(x, y, h * 2)], dist[index(x, y, h * 2 + 1)], cap});
        largest = std::max(largest, d);
        plane[static_cast<std::size_t>(y + R) * W + static_cast<std::size_t>(x + R)] = static_cast<float>(d);
      }
    }
  }
  for (const uint32_t u : ws.touched) {
    dist[u] = unset;
    done[u >> 6] = 0;
  }
  ws.touched.clear();
  return largest;
}

// One slab exactly as capped at sh.cap, through a rising sequence of trial caps c <= sh.cap. A Dijkstra
// pruned at c finds every entry whose cost is <= c exactly (a state on its optimal path has g + lb <= its
// cost <= c), and an entry it reports below c is a real path cost, so below c. Hence when every entry
// comes out below c, the slab is complete: identical to the sh.cap run. Most of the work lies beyond the
// costliest entry (the search area grows with the cap), so a cap just above it is much cheaper: the paper
// library's entries stay below 144 m for C = 200 m. The first trial is `guess` (the costliest entry of the
// slabs done so far with a margin, else the default cap); each failed one is raised by kCapGrowth
// (kCapGrowthInformed after a guess from earlier slabs). Within a
// pass the cap drops further to the largest tentative entry once every entry has one (see fillSlab).
// The relaxations grow steeply with the cap (paper slab 1: 223 M at 153 m, ~100 M at 143 m), hence the
// small margin and growth: a failed trial is cheap beside a generous one.
// A guess from earlier slabs is close (the paper slabs' costliest entries lie within +-4 % of each other),
// so a failed one is raised by only kCapGrowthInformed.
constexpr double kCapGrowth = 1.15, kCapGrowthInformed = 1.05, kGuessMargin = 1.03;
// A trial within one growth step of the cap is skipped for the cap itself: it could save at most the
// work between it and the cap, and when the slab has entries above the cap (a cap below the costliest
// entry, as in configs/paper.yaml) every trial fails, so such a trial is pure loss (paper, C = 120 m: the
// first slab's trial at 112 m cost 65 % of its pass at 120 m).
double fillSlabAdaptive(const SlabShared& sh, int start, double guess, bool informed, Workspace& ws, float* out) {
  const double growth = informed ? kCapGrowthInformed : kCapGrowth;
  double c = std::min(sh.cap, guess);
  for (;;) {
    if (c * growth >= sh.cap) c = sh.cap;
    const double largest = fillSlab(sh, start, c, ws, out);
    if (c >= sh.cap || largest <= c * (1.0 - 1e-9)) return largest;
    c = std::min(sh.cap, c * growth);
  }
}

}  // namespace

schema::HeuristicTable buildHeuristicTable(const Library& lib, double radius_m, int threads) {
  const int R = std::isfinite(radius_m) && radius_m >= 0 ? static_cast<int>(std::floor(radius_m / lib.lattice.resolution_m + 1e-9)) : 0;
  return buildHeuristicTable(lib, radius_m, threads, kHeuristicCapFactor * std::sqrt(2.0) * std::max(R, 1) * lib.lattice.resolution_m);
}

schema::HeuristicTable buildHeuristicTable(const Library& lib, double radius_m, int threads, double cap_m) {
  const auto& L = lib.lattice;
  const int H = L.headingCount(), A = L.alphaCount();
  if (!(std::isfinite(radius_m) && radius_m >= 0)) throw std::invalid_argument("heuristic table: radius must be >= 0");
  if (!(std::isfinite(cap_m) && cap_m > 0)) throw std::invalid_argument("heuristic table: cost cap must be > 0");
  if (threads < 0) throw std::invalid_argument("heuristic table: threads must be >= 0");
  if (H == 0 || A == 0) throw std::invalid_argument("heuristic table: the lattice has no headings or no alpha_e");
  for (int a = 0; a < A; ++a) {
    if (std::abs(L.alpha_e[a] + L.alpha_e[A - 1 - a]) > 1e-9) {
      throw std::invalid_argument("heuristic table: alpha_e is not symmetric about zero");
    }
  }
  const int R = static_cast<int>(std::floor(radius_m / L.resolution_m + 1e-9));
  if (R > 4096) throw std::invalid_argument("heuristic table: radius exceeds 4096 cells");
  const auto syms = model::gridSymmetries();
  const std::vector<int> hmap = model::headingSymmetryTable(L.headingSet());
  detail::requireD4Closed(lib, "heuristic table");

  std::vector<std::vector<Motion>> by_start(static_cast<std::size_t>(H) * A);
  double min_cost = cap_m;
  for (const Primitive& p : lib.primitives) {
    if (p.reduced_away) continue;
    if (!(std::isfinite(p.cost) && p.cost > 0)) throw std::invalid_argument("heuristic table: non-positive primitive cost");
    by_start[p.start_heading * A + p.start_alpha].push_back(
        {p.dx, p.dy, p.end_heading * A + p.end_alpha, static_cast<int8_t>(p.direction), p.cost});
    min_cost = std::min(min_cost, p.cost);
  }
  // Cost per cell of displacement, a lower bound over the primitives (with a margin for rounding).
  double kappa = std::numeric_limits<double>::infinity();
  for (const Primitive& p : lib.primitives) {
    if (p.reduced_away || (p.dx == 0 && p.dy == 0)) continue;
    kappa = std::min(kappa, p.cost / std::hypot(static_cast<double>(p.dx), static_cast<double>(p.dy)));
  }
  if (!std::isfinite(kappa)) kappa = 0.0;
  kappa *= 1.0 - 1e-9;
  for (auto& v : by_start) {  // canonical order (the distances do not depend on it; the run time barely)
    std::sort(v.begin(), v.end(), [](const Motion& a, const Motion& b) {
      return std::tie(a.end, a.dx, a.dy, a.dir, a.cost) < std::tie(b.end, b.dx, b.dy, b.dir, b.cost);
    });
  }

  schema::HeuristicTable t;
  t.radius_cells = R;
  t.cost_cap_m = cap_m;
  std::vector<char> covered(static_cast<std::size_t>(H) * A, 0);
  for (int h = 0; h < H; ++h) {
    for (int a = 0; a < A; ++a) {
      if (covered[h * A + a]) continue;
      t.start_heading.push_back(h);
      t.start_alpha.push_back(a);
      for (int s = 0; s < 8; ++s) covered[hmap[s * H + h] * A + (syms[s].reflects() ? A - 1 - a : a)] = 1;
    }
  }
  const std::size_t W = 2 * static_cast<std::size_t>(R) + 1, slab = W * W * H * A;
  t.cost.assign(t.start_heading.size() * slab, 0.0f);

  SlabShared sh;
  sh.R = R;
  sh.HA = H * A;
  sh.cap = cap_m;
  sh.min_cost = min_cost;
  sh.sw = lib.cost.direction_switch_cost;
  const double per_metre = 1.0 / (L.resolution_m * std::min(1.0, lib.cost.backward_factor));
  auto back = [&](int x, int y) {  // straight-line bound from cell (x, y) into the window
    const int ex = std::max(0, std::abs(x) - R), ey = std::max(0, std::abs(y) - R);
    return std::hypot(ex, ey) / per_metre * (1.0 - 1e-12);
  };
  // Any state of cost <= cap lies within cap * per_metre cells of the origin (B0). Tighter: a state that
  // survives the pruning has kappa |p| <= cost and cost + back(p) <= cap; cells outside that convex region
  // (plus one cell of margin) can never be stored, so the arrays stop there.
  const int B0 = std::max(R, static_cast<int>(std::floor(cap_m * per_metre)) + 1);
  int B = R;
  for (int x = 0; x <= B0; ++x) {
    for (int y = 0; y <= B0; ++y) {
      if (kappa * std::hypot(x, y) * (1.0 - 1e-9) + back(x, y) > cap_m) break;  // convex: the rest of the row too
      B = std::max(B, std::max(x, y));
    }
  }
  sh.B = std::min(B0, B + 1);
  sh.Wb = 2 * sh.B + 1;
  sh.E = sh.B - R;
  sh.back_of.resize(static_cast<std::size_t>(sh.Wb) * sh.Wb);
  for (int y = -sh.B; y <= sh.B; ++y) {
    for (int x = -sh.B; x <= sh.B; ++x) sh.back_of[static_cast<std::size_t>(y + sh.B) * sh.Wb + (x + sh.B)] = back(x, y);
  }
  sh.slack_margin = 1e-9 * (1.0 + cap_m);
  sh.region_of.resize(sh.back_of.size());
  for (int y = -sh.B; y <= sh.B; ++y) {
    for (int x = -sh.B; x <= sh.B; ++x) {
      sh.region_of[static_cast<std::size_t>(y + sh.B) * sh.Wb + (x + sh.B)] = static_cast<uint8_t>(regionOf(x, y, R));
    }
  }
  sh.lists.resize(static_cast<std::size_t>(kRegions) * by_start.size() * 2);
  for (int r = 0; r < kRegions; ++r) {
    for (std::size_t ha = 0; ha < by_start.size(); ++ha) {
      for (int dbit = 0; dbit < 2; ++dbit) {
        auto& v = sh.lists[(r * by_start.size() + ha) * 2 + dbit];
        v = by_start[ha];
        for (Motion& mo : v) {
          mo.step = mo.cost + (mo.dir != (dbit ? 1 : -1) ? sh.sw : 0.0);
          mo.slack = mo.step + lowerDot(r, mo.dx, mo.dy) / per_metre;
          mo.state = mo.end * 2 + (mo.dir > 0 ? 1 : 0);
          mo.cell_offset = mo.dy * sh.Wb + mo.dx;
        }
        std::stable_sort(v.begin(), v.end(), [](const Motion& a, const Motion& b) { return a.slack < b.slack; });
      }
    }
  }
  WorkspacePool<Workspace> spaces;
  // The costliest entry of the slabs finished so far (their order varies with the threads; the results
  // do not, see fillSlabAdaptive).
  std::mutex seen_mutex;
  double seen_largest = 0.0;
  const double first_guess = kHeuristicCapFactor * std::sqrt(2.0) * std::max(R, 1) * L.resolution_m;
  auto work = [&] {
    tbb::parallel_for(0, 4, [&](int side) { sh.side_lb[side] = sideBound(by_start, sh.HA, sh.E, sh.sw, side); });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, t.start_heading.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        const auto lease = spaces.acquire();
                        Workspace& ws = *lease;
                        for (std::size_t k = r.begin(); k != r.end(); ++k) {
                          double guess = first_guess;
                          bool informed = false;
                          {
                            std::lock_guard<std::mutex> lock(seen_mutex);
                            if (seen_largest > 0.0) {
                              guess = seen_largest * kGuessMargin;
                              informed = true;
                            }
                          }
                          const double largest = fillSlabAdaptive(sh, t.start_heading[k] * A + t.start_alpha[k], guess,
                                                                  informed, ws, t.cost.data() + k * slab);
                          std::lock_guard<std::mutex> lock(seen_mutex);
                          seen_largest = std::max(seen_largest, largest);
                        }
                      },
                      tbb::simple_partitioner());
  };
  tbb::task_arena arena(model::resolveThreadCount(threads));
  arena.execute(work);
  return t;
}

std::size_t heuristicTableBytes(const schema::HeuristicTable& t) { return t.cost.size() * sizeof(float); }

}  // namespace g2t::factory
