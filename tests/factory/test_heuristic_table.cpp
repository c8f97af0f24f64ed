// buildHeuristicTable() on the reduced synthetic library: entries equal min(true free-space cost, C) from
// the runtime tests' independent reference Dijkstra (not confined to the window), looked up through
// g2t::runtime::LookupTableHeuristic for canonical and non-canonical starts; identical for 1 and 2
// threads; the estimate (table inside, Euclidean outside) never exceeds the true cost; A* with the table
// returns the same costs as without it; bit for bit the table of the original implementation (kept below
// as `reference::table`) for several radii and caps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "g2t/factory/heuristic_table.hpp"
#include "g2t/factory/reduction.hpp"
#include "g2t/runtime/lookup_heuristic.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/planner_access.hpp"
#include "reference.hpp"
#include "synthetic_library.hpp"

namespace {

// ---------------------------------------------------------------------------------------------------
// The slab Dijkstra as first written (commit f64ae07: straight-line pruning only, the full (2 B0 + 1)^2
// array), kept verbatim as the reference the optimised build must match bit for bit.
namespace reference {
using g2t::schema::Library;
using g2t::schema::Primitive;
struct Motion {
  int32_t dx, dy;
  int32_t end;   // end heading * A + end alpha
  int8_t dir;    // +1 / -1
  double cost;
};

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
      for (int ha = 0; ha < HA; ++ha) {
        const double d = std::min({dist[index(x, y, ha, 0)], dist[index(x, y, ha, 1)], cap});
        out[(static_cast<std::size_t>(ha) * W + (y + R)) * W + (x + R)] = static_cast<float>(d);  // [end][dy][dx]
      }
    }
  }
}


// The whole table the reference way, slabs in the build's canonical start order.
std::vector<float> table(const Library& lib, const g2t::schema::HeuristicTable& shape, double cap) {
  const int H = lib.lattice.headingCount(), A = lib.lattice.alphaCount(), R = shape.radius_cells;
  std::vector<std::vector<Motion>> by_start(static_cast<std::size_t>(H) * A);
  double min_cost = cap;
  for (const Primitive& p : lib.primitives) {
    if (p.reduced_away) continue;
    by_start[p.start_heading * A + p.start_alpha].push_back(
        {p.dx, p.dy, p.end_heading * A + p.end_alpha, static_cast<int8_t>(p.direction), p.cost});
    min_cost = std::min(min_cost, p.cost);
  }
  const std::size_t W = 2 * static_cast<std::size_t>(R) + 1, slab = W * W * H * A;
  std::vector<float> out(shape.start_heading.size() * slab);
  for (std::size_t k = 0; k < shape.start_heading.size(); ++k) {
    fillSlab(lib, by_start, shape.start_heading[k] * A + shape.start_alpha[k], R, cap, min_cost, out.data() + k * slab);
  }
  return out;
}
}  // namespace reference
// ---------------------------------------------------------------------------------------------------

using g2t::runtime::LatticeState;
using g2t::schema::Library;

constexpr double kRadiusM = 4.0;  // 8 cells at r = 0.5 m: small enough for the std::map reference
// For this small-radius table the default cap (2 sqrt(2) R r = 11.3 m) clips ~85 % of the entries of the
// 3 m-turn-radius test rig; 20 m clips ~17 %, so the comparison below checks mostly exact values.
constexpr double kCapM = 20.0;

struct Shared {
  Library lib = [] {
    Library l = g2t::runtime::synth::makeSyntheticLibrary();
    g2t::factory::reducePrimitives(l, 1.2);
    l.heuristic = g2t::factory::buildHeuristicTable(l, kRadiusM, 1, kCapM);
    return l;
  }();
  g2t::runtime::PrimitiveSet set{lib};
  g2t::runtime::LookupTableHeuristic lut{lib};
};
const Shared& shared() {
  static const Shared s;
  return s;
}

const auto kAll = [](const LatticeState&, uint32_t) { return true; };

TEST(HeuristicTable, ShapeCapAndCanonicalStarts) {
  const auto& t = *shared().lib.heuristic;
  EXPECT_EQ(t.radius_cells, 8);
  EXPECT_EQ(t.cost_cap_m, kCapM);
  const auto d = g2t::factory::buildHeuristicTable(shared().lib, kRadiusM, 2);  // the default cap
  EXPECT_NEAR(d.cost_cap_m, g2t::factory::kHeuristicCapFactor * std::sqrt(2.0) * 8 * 0.5, 1e-12);
  for (std::size_t i = 0; i < d.cost.size(); ++i) ASSERT_EQ(d.cost[i], std::min(t.cost[i], static_cast<float>(d.cost_cap_m)));
  // 16 headings x 3 alphas fall into 7 D4 orbits: axis and diagonal headings 2 each, the others 3.
  EXPECT_EQ(t.start_heading.size(), 7u);
  EXPECT_EQ(g2t::factory::heuristicTableBytes(t), 7u * 17 * 17 * 48 * sizeof(float));
  for (float v : t.cost) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, static_cast<float>(t.cost_cap_m));
  }
}

TEST(HeuristicTable, IdenticalForOneAndTwoThreads) {
  const auto& lib = shared().lib;
  const auto two = g2t::factory::buildHeuristicTable(lib, kRadiusM, 2, kCapM);
  EXPECT_EQ(two.cost, lib.heuristic->cost);  // bitwise: float vectors compared element by element
  EXPECT_EQ(two.start_heading, lib.heuristic->start_heading);
  EXPECT_EQ(two.start_alpha, lib.heuristic->start_alpha);
}

TEST(HeuristicTable, AgreesWithReferenceDijkstraIncludingNonCanonicalStarts) {
  const auto& sh = shared();
  const auto& t = *sh.lib.heuristic;
  const double cap = t.cost_cap_m;
  const int R = t.radius_cells;
  int compared = 0, clipped = 0, window_would_be_wrong = 0;
  // Canonical (0,1), (2,0) and non-canonical starts, off the origin so the translation is exercised.
  const std::vector<LatticeState> starts = {{0, 0, 0, 1}, {3, -2, 5, 0}, {-1, 4, 13, 2}, {2, 2, 6, 0},
                                            {0, -3, 11, 1}, {5, 1, 2, 0}, {-2, -2, 15, 2}};
  for (const LatticeState& from : starts) {
    const auto dist = g2t::runtime::synth::dijkstraAll(sh.set, from, kAll, 1 << 20, cap);
    // The same search confined to the window: where it is dearer, a window-confined table would be wrong.
    std::map<g2t::runtime::synth::Key, double> confined;
    {
      // dijkstraAll bounds |x|, |y| around the origin; run it from the start translated to the origin.
      const LatticeState at0{0, 0, from.heading, from.alpha};
      confined = g2t::runtime::synth::dijkstraAll(sh.set, at0, kAll, R, cap);
    }
    for (int dy = -R; dy <= R; ++dy) {
      for (int dx = -R; dx <= R; ++dx) {
        for (int h = 0; h < 16; ++h) {
          for (int a = 0; a < 3; ++a) {
            const LatticeState goal{from.x + dx, from.y + dy, static_cast<int16_t>(h), static_cast<int16_t>(a)};
            const auto it = dist.find({goal.x, goal.y, h, a});
            const double truth = it == dist.end() ? cap : std::min(it->second, cap);
            const double got = sh.lut.tableValue(from, goal);
            ASSERT_NEAR(got, truth, 1e-5 * (1 + truth))
                << "start (" << from.heading << ", " << from.alpha << ") goal (" << dx << ", " << dy << ", " << h
                << ", " << a << ")";
            ASSERT_LE(got, truth) << "inadmissible entry";
            ++compared;
            clipped += it == dist.end();
            const auto ci = confined.find({dx, dy, h, a});
            if (ci == confined.end() || ci->second > truth + 1e-9) ++window_would_be_wrong;
          }
        }
      }
    }
  }
  EXPECT_EQ(compared, static_cast<int>(starts.size()) * (2 * R + 1) * (2 * R + 1) * 48);
  EXPECT_LT(clipped, compared / 2) << "the cap clips most entries: uninformative";
  EXPECT_GT(window_would_be_wrong, 0) << "the test does not discriminate confined from unconfined tables";
  RecordProperty("clipped", clipped);
  RecordProperty("window_would_be_wrong", window_would_be_wrong);
}

TEST(HeuristicTable, EstimateNeverExceedsTrueCostInsideAndOutsideTheRadius) {
  const auto& sh = shared();
  const double big = 20.0;  // m: reference costs up to here, so goals well outside the 4 m window
  std::mt19937 rng(7);
  int outside = 0, inside = 0;
  for (int si = 0; si < 3; ++si) {
    const LatticeState from{0, 0, static_cast<int16_t>(rng() % 16), static_cast<int16_t>(rng() % 3)};
    const auto dist = g2t::runtime::synth::dijkstraAll(sh.set, from, kAll, 1 << 20, big);
    for (const auto& [k, c] : dist) {
      const auto [x, y, h, a] = k;
      if (rng() % 5 != 0) continue;  // sample
      const LatticeState goal{x, y, static_cast<int16_t>(h), static_cast<int16_t>(a)};
      const double e = sh.lut.estimate(from, goal);
      ASSERT_LE(e, c + 1e-9) << "inadmissible at (" << x << ", " << y << ", " << h << ", " << a << ")";
      (std::max(std::abs(x), std::abs(y)) > sh.lib.heuristic->radius_cells ? outside : inside)++;
    }
  }
  EXPECT_GT(outside, 1000);
  EXPECT_GT(inside, 100);
}

// width x height cells with `blocks` random 1..4 m obstacles (deterministic).
g2t::runtime::OccupancyGrid randomMap(int width, int blocks, unsigned seed) {
  std::mt19937 rng(seed);
  const double res = 0.5;
  std::vector<uint8_t> cells(static_cast<std::size_t>(width) * width, 0);
  for (int b = 0; b < blocks; ++b) {
    const int w = 1 + static_cast<int>(rng() % 8), h = 1 + static_cast<int>(rng() % 8);
    const int x0 = static_cast<int>(rng() % static_cast<unsigned>(width - w));
    const int y0 = static_cast<int>(rng() % static_cast<unsigned>(width - h));
    for (int y = y0; y < y0 + h; ++y) {
      for (int x = x0; x < x0 + w; ++x) cells[static_cast<std::size_t>(y) * width + x] = 1;
    }
  }
  return g2t::runtime::OccupancyGrid(width, width, res, 0.0, 0.0, std::move(cells));
}

TEST(HeuristicTable, AStarWithTableFindsTheSameCostsAsWithout) {
  const auto& sh = shared();
  // No wall-clock limit: the searches are bounded by expansions, so the outcome does not depend on load.
  g2t::runtime::PlannerOptions lut_opt;
  lut_opt.limits.max_time_s = 1e9;
  g2t::runtime::PlannerOptions eu_opt = lut_opt;
  eu_opt.use_lookup_table = false;
  g2t::runtime::Planner eu(sh.lib, eu_opt), lut(sh.lib, lut_opt);
  int found = 0;
  for (unsigned seed : {3u, 4u, 5u}) {
    const auto grid = randomMap(48, 6, seed);
    const g2t::runtime::CollisionChecker& checker = g2t::runtime::internal::Access::checkerFor(eu, grid);
    std::mt19937 rng(seed * 11);
    auto freeState = [&] {
      for (;;) {
        const LatticeState s{static_cast<int32_t>(rng() % 48), static_cast<int32_t>(rng() % 48),
                             static_cast<int16_t>(rng() % 16), static_cast<int16_t>(rng() % 3)};
        if (checker.stateFree(s)) return s;
      }
    };
    for (int q = 0; q < 6; ++q) {
      const LatticeState a = freeState(), b = freeState();
      const auto r1 = eu.plan(grid, a, b), r2 = lut.plan(grid, a, b);
      ASSERT_EQ(r1.status, r2.status);
      if (r1.status != g2t::runtime::PlanStatus::kFound) continue;
      EXPECT_NEAR(r1.cost, r2.cost, 1e-6);
      EXPECT_LE(r2.stats.expanded, r1.stats.expanded) << "the table should guide the search";
      ++found;
    }
  }
  EXPECT_GE(found, 6);
}

TEST(HeuristicTable, RejectsBadInput) {
  const auto& lib = shared().lib;
  EXPECT_THROW(g2t::factory::buildHeuristicTable(lib, -1.0, 1), std::invalid_argument);
  EXPECT_THROW(g2t::factory::buildHeuristicTable(lib, 4.0, 1, 0.0), std::invalid_argument);
  Library broken = lib;
  for (auto& p : broken.primitives) {
    if (!p.reduced_away) {
      p.reduced_away = true;  // drops one primitive of an orbit: no longer D4-closed
      break;
    }
  }
  EXPECT_THROW(g2t::factory::buildHeuristicTable(broken, 4.0, 1), std::invalid_argument);
}

TEST(HeuristicTable, BitIdenticalToTheReferenceImplementation) {
  const auto& lib = shared().lib;
  for (const auto& [radius, cap] : std::vector<std::pair<double, double>>{{4.0, 20.0}, {2.0, 30.0}, {6.0, 12.0}, {0.5, 8.0}}) {
    for (int threads : {1, 2}) {
      const auto t = g2t::factory::buildHeuristicTable(lib, radius, threads, cap);
      const auto want = reference::table(lib, t, cap);
      ASSERT_EQ(t.cost.size(), want.size());
      std::size_t differ = 0;
      for (std::size_t i = 0; i < want.size(); ++i) differ += t.cost[i] != want[i];
      EXPECT_EQ(differ, 0u) << "radius " << radius << " m, cap " << cap << " m, " << threads << " threads";
    }
  }
}

}  // namespace
