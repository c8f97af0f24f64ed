// buildHeuristicTable(): one capped free-space Dijkstra per canonical start class (see heuristic_table.hpp).
#include "g2t/factory/heuristic_table.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <vector>

#include "g2t/model/lattice.hpp"

namespace g2t::factory {
namespace {

using schema::Library;
using schema::Primitive;

struct Motion {
  int32_t dx, dy;
  int32_t end;   // end heading * A + end alpha
  int8_t dir;    // +1 / -1
  double cost;
};

// Images of one transition under D4 must cost the same up to this (relative, with a floor of 1 m).
constexpr double kSymmetryCostTol = 1e-6;

void requireSymmetric(const Library& lib, const std::vector<int>& hmap) {
  const int A = lib.lattice.alphaCount(), H = lib.lattice.headingCount();
  using Key = std::tuple<int, int, int, int, int, int, int>;
  std::map<Key, double> cheapest;
  for (const Primitive& p : lib.primitives) {
    if (p.reduced_away) continue;
    const Key k{p.start_heading, p.start_alpha, p.end_heading, p.end_alpha, p.dx, p.dy, static_cast<int>(p.direction)};
    auto [it, fresh] = cheapest.emplace(k, p.cost);
    if (!fresh) it->second = std::min(it->second, p.cost);
  }
  const auto syms = model::gridSymmetries();
  for (const auto& [k, c] : cheapest) {
    const auto [sh, sa, eh, ea, dx, dy, dir] = k;
    for (int s = 0; s < 8; ++s) {
      const bool r = syms[s].reflects();
      const model::GridVec d = syms[s].apply({dx, dy});
      const Key img{hmap[s * H + sh], r ? A - 1 - sa : sa, hmap[s * H + eh], r ? A - 1 - ea : ea, d.x, d.y, dir};
      const auto it = cheapest.find(img);
      if (it == cheapest.end() || std::abs(it->second - c) > kSymmetryCostTol * std::max(1.0, c)) {
        std::ostringstream os;
        os << "heuristic table: the primitive set is not closed under grid symmetry " << s << " (transition (" << sh
           << ", " << sa << ") -> (" << dx << ", " << dy << ", " << eh << ", " << ea << "), direction " << dir << ")";
        throw std::invalid_argument(os.str());
      }
    }
  }
}

// The capped Dijkstra of one slab, written into `out` (W * W * H * A floats).
void fillSlab(const Library& lib, const std::vector<std::vector<Motion>>& by_start, int start, int R, double cap,
              double min_cost, float* out) {
  const int HA = lib.lattice.headingCount() * lib.lattice.alphaCount();
  const double per_metre = 1.0 / (lib.lattice.resolution_m * std::min(1.0, lib.cost.backward_factor));
  const double sw = lib.cost.direction_switch_cost;
  // Any state of cost <= cap lies within cap * per_metre cells of the origin.
  const int B = std::max(R, static_cast<int>(std::floor(cap * per_metre)) + 1);
  const int Wb = 2 * B + 1;
  const std::size_t n = static_cast<std::size_t>(Wb) * Wb * HA * 2;
  std::vector<double> dist(n, cap * 2 + 1.0);
  std::vector<char> done(n, 0);
  // Buckets of width w < every edge cost: a bucket's states never improve each other (Dial/radix-style),
  // so taking them in insertion order is exact. The margin absorbs rounding in floor(d / w).
  const double w = min_cost * (1.0 - 1e-9);
  std::vector<std::vector<uint32_t>> bucket(static_cast<std::size_t>(std::floor(cap / w)) + 2);
  auto index = [&](int x, int y, int ha, int dbit) {
    return static_cast<uint32_t>(((static_cast<std::size_t>(y + B) * Wb + (x + B)) * HA + ha) * 2 + dbit);
  };
  // Lower bound on the cost from cell (x, y) back into the window.
  auto back = [&](int x, int y) {
    const int ex = std::max(0, std::abs(x) - R), ey = std::max(0, std::abs(y) - R);
    return std::hypot(ex, ey) / per_metre * (1.0 - 1e-12);
  };
  for (int dbit = 0; dbit < 2; ++dbit) {  // no previous direction: either first direction is free
    const uint32_t s = index(0, 0, start, dbit);
    dist[s] = 0.0;
    bucket[0].push_back(s);
  }
  for (std::size_t b = 0; b < bucket.size(); ++b) {
    for (std::size_t i = 0; i < bucket[b].size(); ++i) {
      const uint32_t s = bucket[b][i];
      if (done[s]) continue;
      done[s] = 1;
      const double g = dist[s];
      uint32_t rest = s;
      const int dbit = static_cast<int>(rest % 2);
      rest /= 2;
      const int ha = static_cast<int>(rest % HA);
      rest /= HA;
      const int x = static_cast<int>(rest % Wb) - B, y = static_cast<int>(rest / Wb) - B;
      const int last = dbit ? 1 : -1;
      for (const Motion& mo : by_start[ha]) {
        const int nx = x + mo.dx, ny = y + mo.dy;
        if (std::abs(nx) > B || std::abs(ny) > B) continue;
        const double ng = g + mo.cost + (mo.dir != last ? sw : 0.0);
        if (ng > cap || ng + back(nx, ny) > cap) continue;
        const uint32_t t = index(nx, ny, mo.end, mo.dir > 0 ? 1 : 0);
        if (ng >= dist[t]) continue;
        dist[t] = ng;
        bucket[static_cast<std::size_t>(std::floor(ng / w))].push_back(t);
      }
    }
    std::vector<uint32_t>().swap(bucket[b]);
  }
  const int W = 2 * R + 1;
  for (int y = -R; y <= R; ++y) {
    for (int x = -R; x <= R; ++x) {
      float* cell = out + (static_cast<std::size_t>(y + R) * W + (x + R)) * HA;
      for (int ha = 0; ha < HA; ++ha) {
        const double d = std::min({dist[index(x, y, ha, 0)], dist[index(x, y, ha, 1)], cap});
        cell[ha] = static_cast<float>(d);
      }
    }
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
  model::HeadingSet hs;
  hs.vectors = L.heading_vectors;
  hs.angles = L.heading_angles;
  const auto syms = model::gridSymmetries();
  std::vector<int> hmap(8 * static_cast<std::size_t>(H));
  for (int s = 0; s < 8; ++s) {
    for (int h = 0; h < H; ++h) hmap[s * H + h] = model::mapHeading(hs, syms[s], h);
  }
  requireSymmetric(lib, hmap);

  std::vector<std::vector<Motion>> by_start(static_cast<std::size_t>(H) * A);
  double min_cost = cap_m;
  for (const Primitive& p : lib.primitives) {
    if (p.reduced_away) continue;
    if (!(std::isfinite(p.cost) && p.cost > 0)) throw std::invalid_argument("heuristic table: non-positive primitive cost");
    by_start[p.start_heading * A + p.start_alpha].push_back(
        {p.dx, p.dy, p.end_heading * A + p.end_alpha, static_cast<int8_t>(p.direction), p.cost});
    min_cost = std::min(min_cost, p.cost);
  }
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
  auto work = [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, t.start_heading.size(), 1),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t k = r.begin(); k != r.end(); ++k) {
                          fillSlab(lib, by_start, t.start_heading[k] * A + t.start_alpha[k], R, cap_m, min_cost,
                                   t.cost.data() + k * slab);
                        }
                      });
  };
  if (threads == 0) {
    work();
  } else {
    tbb::task_arena arena(threads);
    arena.execute(work);
  }
  return t;
}

std::size_t heuristicTableBytes(const schema::HeuristicTable& t) { return t.cost.size() * sizeof(float); }

}  // namespace g2t::factory
