// LateralBound: per (start class, last direction) one Dijkstra over (class, direction, cross offset).
#include "g2t/runtime/lateral_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>

#include "float_bounds.hpp"
#include "parallel_for.hpp"
#include "g2t/model/lattice.hpp"
#include "g2t/model/thread_count.hpp"

namespace g2t::runtime {

namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();

struct Edge {
  uint32_t end2;  // end class * 2 + (direction bit: 0 forward, 1 backward)
  int32_t dy;     // cross displacement, cells
  double w;       // reduced weight cost - scale r dx (>= 0)
};

// Rotation by k * 90 degrees (gridSymmetries()[k]) and its inverse.
model::GridSymmetry rotation(int k) { return model::gridSymmetries()[static_cast<std::size_t>(k & 3)]; }

}  // namespace

LateralBound::LateralBound(const PrimitiveSet& set, int max_offset_cells, int threads, const std::vector<float>* stored)
    : p_(max_offset_cells),
      threads_(model::resolveThreadCount(threads)) {
  if (max_offset_cells < 1 || max_offset_cells > 4096) {
    throw std::invalid_argument("lateral bound: max_offset_cells = " + std::to_string(max_offset_cells) +
                                " must be in [1, 4096]");
  }
  const schema::Library& lib = set.library();
  headings_ = set.headingCount();
  alphas_ = set.alphaCount();
  classes_ = headings_ * alphas_;
  scale_res_ = std::min(1.0, lib.cost.backward_factor) * lib.lattice.resolution_m;
  // Heading maps for the four rotations; a heading set not closed under them keeps u = +x only.
  std::vector<int> hmap;
  try {
    hmap = model::headingSymmetryTable(lib.lattice.headingSet());
  } catch (const std::exception&) {
    hmap.clear();
  }
  if (!hmap.empty()) hflip_.assign(hmap.begin() + 4 * headings_, hmap.begin() + 5 * headings_);
  for (int k = 0; k < 4; ++k) unrotation_[k] = rotation(4 - k);
  for (int k = 0; k < 4; ++k) {
    if (k > 0 && hmap.empty()) break;
    unrotate_[k].resize(headings_);
    const int inv = (4 - k) & 3;
    for (int h = 0; h < headings_; ++h) unrotate_[k][h] = k == 0 ? h : hmap[static_cast<std::size_t>(inv) * headings_ + h];
  }
  // Rotation closure with equal (cheapest) costs: one table serves every direction.
  bool closed = !hmap.empty();
  if (closed) {
    using Key = std::tuple<int, int, int, int, int>;  // start class, dx, dy, end class, direction
    std::map<Key, double> cheapest;
    for (int h = 0; h < headings_; ++h) {
      for (int a = 0; a < alphas_; ++a) {
        for (uint32_t m = set.motionsBegin(h, a); m < set.motionsEnd(h, a); ++m) {
          const Motion& mo = set.motions()[m];
          const Key key{h * alphas_ + a, mo.dx, mo.dy, mo.end_heading * alphas_ + mo.end_alpha, mo.direction};
          auto [it, fresh] = cheapest.emplace(key, mo.cost);
          if (!fresh) it->second = std::min(it->second, mo.cost);
        }
      }
    }
    const model::GridSymmetry r = rotation(1);
    for (const auto& [key, c] : cheapest) {
      const auto [sc, dx, dy, ec, dir] = key;
      const model::GridVec d = r.apply({dx, dy});
      const Key img{hmap[static_cast<std::size_t>(headings_) + sc / alphas_] * alphas_ + sc % alphas_, d.x, d.y,
                    hmap[static_cast<std::size_t>(headings_) + ec / alphas_] * alphas_ + ec % alphas_, dir};
      const auto it = cheapest.find(img);
      if (it == cheapest.end() || std::abs(it->second - c) > 1e-9 * std::max(1.0, c)) {
        closed = false;
        break;
      }
    }
  }
  const int tables = closed ? 1 : (unrotate_[1].empty() ? 1 : 4);
  if (stored) {
    const std::size_t per = static_cast<std::size_t>(classes_) * 3 * classes_ * (2 * static_cast<std::size_t>(p_) + 1);
    if (stored->size() != per * tables) {
      throw std::invalid_argument("lateral bound: stored tables of " + std::to_string(stored->size()) + " values, expected " +
                                  std::to_string(tables) + " x " + std::to_string(per));
    }
    for (int k = 0; k < tables; ++k) table_.push_back(stored->data() + per * static_cast<std::size_t>(k));  // in place
    return;
  }
  for (int k = 0; k < tables; ++k) tables_.push_back(build(set, k));
  for (const auto& t : tables_) table_.push_back(t.data());
}

std::vector<float> LateralBound::tables() const {
  std::vector<float> all;
  const std::size_t per = static_cast<std::size_t>(classes_) * 3 * classes_ * (2 * static_cast<std::size_t>(p_) + 1);
  for (const float* t : table_) all.insert(all.end(), t, t + per);
  return all;
}

std::vector<float> LateralBound::build(const PrimitiveSet& set, int k) const {
  const int P = p_, W = 2 * P + 1, C = classes_;
  const double sw = set.library().cost.direction_switch_cost;
  // The motions seen from a frame rotated by -k * 90 degrees (u = +x there), cheapest per
  // (start, end, direction, dy) in reduced weight.
  const model::GridSymmetry& inv = unrotation_[k];
  std::vector<std::vector<Edge>> edges(C);
  bool mirrored = false;
  auto mirror = [&](int c) { return hflip_[c / alphas_] * alphas_ + (alphas_ - 1 - c % alphas_); };
  {
    std::vector<std::map<std::pair<uint32_t, int32_t>, double>> best(C);
    for (int h = 0; h < headings_; ++h) {
      for (int a = 0; a < alphas_; ++a) {
        for (uint32_t m = set.motionsBegin(h, a); m < set.motionsEnd(h, a); ++m) {
          const Motion& mo = set.motions()[m];
          const model::GridVec d = inv.apply({mo.dx, mo.dy});
          const int sc = unrotate_[k][h] * alphas_ + a;
          const uint32_t end2 = static_cast<uint32_t>((unrotate_[k][mo.end_heading] * alphas_ + mo.end_alpha) * 2 +
                                                      (mo.direction > 0 ? 0 : 1));
          // >= 0 up to round-off (cost >= scale length >= scale |d|); clamped (margin in estimate()).
          const double w = std::max(0.0, mo.cost - scale_res_ * d.x);
          auto [it, fresh] = best[sc].emplace(std::make_pair(end2, d.y), w);
          if (!fresh) it->second = std::min(it->second, w);
        }
      }
    }
    for (int c = 0; c < C; ++c) {
      for (const auto& [key, w] : best[c]) edges[c].push_back({key.first, key.second, w});
    }
    // Closed under the reflection y -> -y (heading mirrored, alpha_e -> -alpha_e, dy -> -dy) with equal
    // weights: the rows of a mirrored start are the mirrored rows, so only one of each pair is searched.
    if (!hflip_.empty()) {
      mirrored = true;
      for (int c = 0; c < C && mirrored; ++c) {
        for (const auto& [key, w] : best[c]) {
          const uint32_t me = static_cast<uint32_t>(mirror(static_cast<int>(key.first >> 1)) * 2) + (key.first & 1);
          const auto it = best[mirror(c)].find({me, -key.second});
          if (it == best[mirror(c)].end() || std::abs(it->second - w) > 1e-9 * std::max(1.0, w)) {
            mirrored = false;
            break;
          }
        }
      }
    }
  }
  std::vector<float> out(static_cast<std::size_t>(C) * 3 * C * W, kInfF);
  const std::size_t nodes = static_cast<std::size_t>(C) * 2 * W;
  auto node = [&](uint32_t c2, int p) { return static_cast<uint32_t>(c2 * W + (p + P)); };
  // The searches: (start, last direction) for every start that is not the mirror image of a lower one.
  std::vector<std::pair<int, int>> jobs;
  for (int sc = 0; sc < C; ++sc) {
    if (mirrored && mirror(sc) < sc) continue;
    for (int last = 1; last <= 2; ++last) jobs.push_back({sc, last});
  }
  // Label-correcting search over buckets of width kBucket m (Dial's algorithm, but a node improved
  // inside the bucket being scanned is appended and scanned again, so the result is exact although
  // weights below the width exist); the last bucket takes every larger cost. ~3x faster than a binary
  // heap here. Each job writes its own rows of `out`.
  constexpr double kBucket = 0.25;
  constexpr std::size_t kBuckets = 2048;
  detail::parallelFor(jobs.size(), threads_, [&] {
    struct Scratch {
      std::vector<double> dist, scanned;  // scanned: the cost a node was last scanned at
      std::vector<std::vector<uint32_t>> bucket;
    };
    auto ws = std::make_shared<Scratch>();
    ws->dist.resize(nodes);
    ws->scanned.resize(nodes);
    ws->bucket.resize(kBuckets);
    return [&, ws](std::size_t j) {
      const auto [sc, last] = jobs[j];
      std::vector<double>& dist = ws->dist;
      std::vector<double>& scanned = ws->scanned;
      auto& bucket = ws->bucket;
      std::fill(dist.begin(), dist.end(), std::numeric_limits<double>::infinity());
      std::fill(scanned.begin(), scanned.end(), -1.0);
      const uint32_t s0 = node(static_cast<uint32_t>(sc * 2 + (last - 1)), 0);
      dist[s0] = 0.0;
      bucket[0].push_back(s0);
      for (std::size_t b = 0; b < kBuckets; ++b) {
        for (std::size_t i = 0; i < bucket[b].size(); ++i) {
          const uint32_t n = bucket[b][i];
          const double g = dist[n];
          if (g == scanned[n]) continue;  // already scanned at this cost
          scanned[n] = g;
          const uint32_t c2 = n / W;
          const int p = static_cast<int>(n % W) - P;
          const int dbit = static_cast<int>(c2 & 1);
          for (const Edge& e : edges[c2 >> 1]) {
            const double ng = g + e.w + (dbit != static_cast<int>(e.end2 & 1) ? sw : 0.0);
            // Landing offsets: one, or at a boundary node (standing for all offsets beyond) a range.
            int lo = std::clamp(p + e.dy, -P, P), hi = lo;
            if (p == P && e.dy < 0) hi = P;
            if (p == -P && e.dy > 0) lo = -P;
            for (int q = lo; q <= hi; ++q) {
              const uint32_t t = node(e.end2, q);
              if (ng < dist[t]) {
                dist[t] = ng;
                bucket[std::min(kBuckets - 1, std::max(b, static_cast<std::size_t>(ng / kBucket)))].push_back(t);
              }
            }
          }
        }
        bucket[b].clear();
      }
      for (int gc = 0; gc < C; ++gc) {
        float* row = out.data() + ((static_cast<std::size_t>(sc) * 3 + last) * C + gc) * W;
        for (int q = -P; q <= P; ++q) {
          row[q + P] = detail::floatDown(std::min(dist[node(static_cast<uint32_t>(gc * 2), q)],
                                          dist[node(static_cast<uint32_t>(gc * 2 + 1), q)]));
        }
      }
    };
  });
  for (int sc = 0; sc < C; ++sc) {
    if (mirrored && mirror(sc) < sc) {  // the mirror image of a start already searched
      const int ms = mirror(sc);
      for (int last = 1; last < 3; ++last) {
        for (int gc = 0; gc < C; ++gc) {
          float* row = out.data() + ((static_cast<std::size_t>(sc) * 3 + last) * C + gc) * W;
          const float* img = out.data() + ((static_cast<std::size_t>(ms) * 3 + last) * C + mirror(gc)) * W;
          for (int q = 0; q < W; ++q) row[q] = img[W - 1 - q];
        }
      }
    }
    for (int gc = 0; gc < C; ++gc) {  // no previous direction: the first motion is free either way
      float* none = out.data() + (static_cast<std::size_t>(sc) * 3 * C + gc) * W;
      const float* fwd = none + static_cast<std::size_t>(C) * W;
      const float* bwd = fwd + static_cast<std::size_t>(C) * W;
      for (int q = 0; q < W; ++q) none[q] = std::min(fwd[q], bwd[q]);
    }
  }
  return out;
}

double LateralBound::estimate(const LatticeState& from, int last, const LatticeState& goal) const {
  if (from == goal) return 0.0;
  const int P = p_, W = 2 * P + 1, C = classes_;
  const int dx = goal.x - from.x, dy = goal.y - from.y;
  double best = 0.0;
  for (int k = 0; k < 4 && !unrotate_[k].empty(); ++k) {
    // The query seen from the frame rotated by -k * 90 degrees: u = +x there.
    const model::GridVec d_rot = unrotation_[k].apply({dx, dy});
    const int ux = d_rot.x, vy = d_rot.y;
    const int sc = unrotate_[k][from.heading] * alphas_ + from.alpha;
    const int gc = unrotate_[k][goal.heading] * alphas_ + goal.alpha;
    const float* t = table_[table_.size() == 1 ? 0 : static_cast<std::size_t>(k)];
    const float d = t[((static_cast<std::size_t>(sc) * 3 + last) * C + gc) * W + (std::clamp(vy, -P, P) + P)];
    best = std::max(best, scale_res_ * ux + static_cast<double>(d));
  }
  if (!std::isfinite(best)) return best;
  return best - 1e-6 * (1.0 + best);  // margin for the clamped round-off in w and the float sums
}

std::size_t LateralBound::bytes() const {
  std::size_t b = 0;
  for (const auto& t : tables_) b += t.size() * sizeof(float);
  return b;
}

}  // namespace g2t::runtime
