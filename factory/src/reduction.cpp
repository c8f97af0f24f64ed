// reducePrimitives(): the Section IV-B reduction (see reduction.hpp for the order and the guarantee).
#include "g2t/factory/reduction.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "g2t/model/lattice.hpp"

namespace g2t::factory {
namespace {

using schema::Direction;
using schema::Library;
using schema::Primitive;

// Relative slack on the bound m * c(p): equal-cost combinations summed in a different order must count.
constexpr double kBoundSlack = 1e-9;
// Images of one transition under D4 must cost the same up to this (relative, with a floor of 1 m).
constexpr double kSymmetryCostTol = 1e-6;

using Key = std::tuple<int, int, int, int, int, int, int>;  // sh, sa, eh, ea, dx, dy, dir

Key keyOf(const Primitive& p) {
  return {p.start_heading, p.start_alpha, p.end_heading, p.end_alpha, p.dx, p.dy, static_cast<int>(p.direction)};
}

struct Motion {  // one transition as the search sees it
  int32_t dx, dy;
  int16_t end_heading, end_alpha;
  int8_t dir;        // +1 / -1
  double cost;
  int32_t trans;     // index into the transition list
};

// The A* search of step 3 (heuristic: straight-line distance to p's end times min(1, backward_factor),
// admissible and consistent; states pruned when g + h exceeds the bound). Few states pass the bound, so
// the visited states live in a hash map that is cleared, not freed, between runs.
class BoundedSearch {
 public:
  BoundedSearch(const Library& lib, const std::vector<std::vector<Motion>>& by_start)
      : by_start_(by_start),
        A_(lib.lattice.alphaCount()),
        switch_(lib.cost.direction_switch_cost),
        per_metre_(1.0 / (lib.lattice.resolution_m * std::min(1.0, lib.cost.backward_factor))) {}

  // Cheapest sequence (transition indices) from (0, 0, sh, sa) leaving with `dir` to (dx, dy, eh, ea)
  // arriving with `dir`, using transitions whose orbit is not flagged in `absent`, of cost <= bound.
  // Returns false if there is none.
  bool run(int sh, int sa, int dx, int dy, int eh, int ea, int dir, double bound,
           const std::vector<int32_t>& orbit_of, const std::vector<char>& absent, std::vector<int32_t>& seq) {
    nodes_.clear();
    const double tx = dx, ty = dy;
    auto h = [&](int x, int y) { return std::hypot(tx - x, ty - y) / per_metre_ * (1.0 - 1e-12); };
    const int dbit = dir > 0 ? 1 : 0;
    const uint64_t seed = pack(0, 0, sh, sa, dbit), goal = pack(dx, dy, eh, ea, dbit);
    if (goal == seed) return false;
    using Entry = std::tuple<double, uint64_t, double>;  // f, state, g (ties broken by the packed state)
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    nodes_[seed] = {0.0, seed, -1};
    open.emplace(h(0, 0), seed, 0.0);
    while (!open.empty()) {
      const auto [f, s, g] = open.top();
      open.pop();
      (void)f;
      if (g > nodes_[s].g) continue;
      ++expanded_;
      if (s == goal) {
        seq.clear();
        for (uint64_t v = goal; v != seed;) {
          const Node& nd = nodes_[v];
          seq.push_back(nd.via);
          v = nd.parent;
        }
        std::reverse(seq.begin(), seq.end());
        return true;
      }
      int x, y, hh, aa, db;
      unpack(s, x, y, hh, aa, db);
      const int last = db ? 1 : -1;
      for (const Motion& mo : by_start_[hh * A_ + aa]) {
        if (absent[orbit_of[mo.trans]]) continue;
        if (s == seed && mo.dir != dir) continue;  // the replacement starts with p's direction
        const int nx = x + mo.dx, ny = y + mo.dy;
        const double ng = g + mo.cost + (mo.dir != last ? switch_ : 0.0);
        const double nf = ng + h(nx, ny);
        if (nf > bound) continue;
        const uint64_t t = pack(nx, ny, mo.end_heading, mo.end_alpha, mo.dir > 0 ? 1 : 0);
        auto [it, fresh] = nodes_.try_emplace(t, Node{ng, s, mo.trans});
        if (!fresh) {
          if (it->second.g <= ng) continue;
          it->second = {ng, s, mo.trans};
        }
        open.emplace(nf, t, ng);
      }
    }
    return false;
  }

  std::size_t expanded_ = 0;  // states expanded over all runs

 private:
  struct Node {
    double g;
    uint64_t parent;
    int32_t via;  // transition that reached it
  };
  static constexpr int kOff = 1 << 20;  // positions offset into 21 bits (|x|, |y| < 2^20 cells)
  static uint64_t pack(int x, int y, int h, int a, int dbit) {
    return (static_cast<uint64_t>(x + kOff) << 43) | (static_cast<uint64_t>(y + kOff) << 22) |
           (static_cast<uint64_t>(h) << 8) | (static_cast<uint64_t>(a) << 1) | static_cast<uint64_t>(dbit);
  }
  static void unpack(uint64_t s, int& x, int& y, int& h, int& a, int& dbit) {
    dbit = static_cast<int>(s & 1);
    a = static_cast<int>((s >> 1) & 0x7F);
    h = static_cast<int>((s >> 8) & 0x3FFF);
    y = static_cast<int>((s >> 22) & 0x1FFFFF) - kOff;
    x = static_cast<int>(s >> 43) - kOff;
  }

  const std::vector<std::vector<Motion>>& by_start_;
  int A_;
  double switch_, per_metre_;
  std::unordered_map<uint64_t, Node> nodes_;
};

struct Orbit {
  int32_t rep = -1;                 // transition index of the representative
  std::vector<int32_t> members;     // transition indices (rep first), unique
  std::vector<int8_t> sym_of;       // per member: a symmetry mapping rep onto it
  bool removed = false;
  std::vector<int32_t> replacement; // transition indices, for the representative
};

}  // namespace

std::string toString(const ReductionReport& r) {
  std::ostringstream os;
  os.precision(4);
  os << "reduction m = " << r.m << ": |P| = " << r.primitives_before << " -> |P'| = " << r.primitives_after << " ("
     << r.reduction_percent << " % removed); per start " << r.min_per_start_before << "-" << r.max_per_start_before
     << " -> " << r.min_per_start_after << "-" << r.max_per_start_after << "; " << r.duplicates << " duplicates, "
     << r.orbits << " D4 orbits (" << r.orbits_removed << " removed, " << r.kept_by_recheck
     << " kept to protect earlier removals), " << r.searches << " searches (" << r.expanded << " states expanded), " << r.seconds << " s";
  return os.str();
}

ReductionReport reducePrimitives(Library& lib, double m) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(std::isfinite(m) && m >= 1.0)) throw std::invalid_argument("reduction: m must be >= 1, got " + std::to_string(m));
  const auto& L = lib.lattice;
  const int H = L.headingCount(), A = L.alphaCount();
  if (H == 0 || A == 0 || H > 16383 || A > 127) {
    throw std::invalid_argument("reduction: the lattice needs 1..16383 headings and 1..127 alpha_e");
  }
  for (int a = 0; a < A; ++a) {
    if (std::abs(L.alpha_e[a] + L.alpha_e[A - 1 - a]) > 1e-9) {
      throw std::invalid_argument("reduction: alpha_e is not symmetric about zero; reflections cannot be applied");
    }
  }
  model::HeadingSet hs;
  hs.vectors = L.heading_vectors;
  hs.angles = L.heading_angles;
  const auto syms = model::gridSymmetries();
  std::vector<int> hmap(8 * static_cast<std::size_t>(H));
  for (int s = 0; s < 8; ++s) {
    for (int h = 0; h < H; ++h) hmap[s * H + h] = model::mapHeading(hs, syms[s], h);
  }
  auto mapKey = [&](const Key& k, int s) {
    const auto [sh, sa, eh, ea, dx, dy, dir] = k;
    const bool r = syms[s].reflects();
    const model::GridVec d = syms[s].apply({dx, dy});
    return Key{hmap[s * H + sh], r ? A - 1 - sa : sa, hmap[s * H + eh], r ? A - 1 - ea : ea, d.x, d.y, dir};
  };

  auto& P = lib.primitives;
  ReductionReport rep;
  rep.m = m;
  rep.primitives_before = P.size();
  for (Primitive& p : P) {
    p.reduced_away = false;
    p.replaced_by.clear();
    if (std::abs(p.dx) >= (1 << 19) || std::abs(p.dy) >= (1 << 19)) {
      throw std::invalid_argument("reduction: a primitive's displacement exceeds 2^19 cells");
    }
    if (p.start_heading < 0 || p.start_heading >= H || p.end_heading < 0 || p.end_heading >= H || p.start_alpha < 0 ||
        p.start_alpha >= A || p.end_alpha < 0 || p.end_alpha >= A || !(std::isfinite(p.cost) && p.cost > 0)) {
      throw std::invalid_argument("reduction: a primitive has an out-of-range state index or a non-positive cost");
    }
  }

  // Step 1: transitions and their cheapest representative.
  std::map<Key, std::vector<int32_t>> groups;
  for (std::size_t i = 0; i < P.size(); ++i) groups[keyOf(P[i])].push_back(static_cast<int32_t>(i));
  std::vector<int32_t> trans_prim;                   // transition -> primitive index
  std::vector<Key> trans_key;
  std::map<Key, int32_t> trans_of;
  std::vector<std::pair<int32_t, int32_t>> duplicates;  // (primitive, transition)
  for (auto& [k, ids] : groups) {
    std::sort(ids.begin(), ids.end(), [&](int32_t a, int32_t b) {
      const Primitive &pa = P[a], &pb = P[b];
      return std::tie(pa.cost, pa.level, pa.T, pa.length_m, a) < std::tie(pb.cost, pb.level, pb.T, pb.length_m, b);
    });
    const int32_t t = static_cast<int32_t>(trans_prim.size());
    trans_of[k] = t;
    trans_prim.push_back(ids[0]);
    trans_key.push_back(k);
    for (std::size_t j = 1; j < ids.size(); ++j) duplicates.emplace_back(ids[j], t);
  }
  const std::size_t T = trans_prim.size();
  auto costOf = [&](int32_t t) { return P[trans_prim[t]].cost; };

  // Step 2: D4 images and orbits.
  std::vector<int32_t> image(T * 8);
  for (std::size_t t = 0; t < T; ++t) {
    for (int s = 0; s < 8; ++s) {
      const auto it = trans_of.find(mapKey(trans_key[t], s));
      const double c = costOf(static_cast<int32_t>(t));
      if (it == trans_of.end() || std::abs(costOf(it->second) - c) > kSymmetryCostTol * std::max(1.0, c)) {
        const auto [sh, sa, eh, ea, dx, dy, dir] = trans_key[t];
        std::ostringstream os;
        os << "reduction: the primitive set is not closed under grid symmetry " << s << ": transition (" << sh << ", "
           << sa << ") -> (" << dx << ", " << dy << ", " << eh << ", " << ea << "), direction " << dir
           << (it == trans_of.end() ? " has no image" : " has an image of a different cost");
        throw std::invalid_argument(os.str());
      }
      image[t * 8 + s] = it->second;
    }
  }
  // Canonical start of each start (h, a): the lowest h * A + a in its orbit.
  std::vector<int> canon_start(static_cast<std::size_t>(H) * A);
  for (int h = 0; h < H; ++h) {
    for (int a = 0; a < A; ++a) {
      int best = h * A + a;
      for (int s = 0; s < 8; ++s) best = std::min(best, hmap[s * H + h] * A + (syms[s].reflects() ? A - 1 - a : a));
      canon_start[h * A + a] = best;
    }
  }
  std::vector<int32_t> orbit_of(T, -1);
  std::vector<Orbit> orbits;
  for (std::size_t t = 0; t < T; ++t) {  // trans_key is sorted, so the first canonical-start member is the rep
    const auto& k = trans_key[t];
    const int start = std::get<0>(k) * A + std::get<1>(k);
    if (orbit_of[t] >= 0 || canon_start[start] != start) continue;
    Orbit o;
    o.rep = static_cast<int32_t>(t);
    for (int s = 0; s < 8; ++s) {
      const int32_t j = image[t * 8 + s];
      if (orbit_of[j] >= 0) continue;
      orbit_of[j] = static_cast<int32_t>(orbits.size());
      o.members.push_back(j);
      o.sym_of.push_back(static_cast<int8_t>(s));
    }
    orbits.push_back(std::move(o));
  }
  if (std::count(orbit_of.begin(), orbit_of.end(), -1) != 0) throw std::logic_error("reduction: orbit without a canonical member");

  // Step 3: the greedy pass.
  std::vector<int32_t> order(orbits.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int32_t>(i);
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    const int32_t ra = orbits[a].rep, rb = orbits[b].rep;
    return std::make_tuple(costOf(ra), trans_key[ra]) < std::make_tuple(costOf(rb), trans_key[rb]);
  });
  std::vector<std::vector<Motion>> by_start(static_cast<std::size_t>(H) * A);
  for (std::size_t t = 0; t < T; ++t) {  // in key order: canonical, independent of the input order
    const auto [sh, sa, eh, ea, dx, dy, dir] = trans_key[t];
    by_start[sh * A + sa].push_back({dx, dy, static_cast<int16_t>(eh), static_cast<int16_t>(ea),
                                     static_cast<int8_t>(dir), costOf(static_cast<int32_t>(t)),
                                     static_cast<int32_t>(t)});
  }
  BoundedSearch search(lib, by_start);
  std::vector<char> absent(orbits.size(), 0);
  auto searchFor = [&](int32_t t, std::vector<int32_t>& seq) {
    const auto [sh, sa, eh, ea, dx, dy, dir] = trans_key[t];
    ++rep.searches;
    return search.run(sh, sa, dx, dy, eh, ea, dir, m * costOf(t) * (1.0 + kBoundSlack), orbit_of, absent, seq);
  };
  std::vector<int32_t> seq;
  std::vector<std::pair<int32_t, std::vector<int32_t>>> rechecked;
  for (const int32_t oi : order) {
    Orbit& o = orbits[oi];
    absent[oi] = 1;
    bool remove = searchFor(o.rep, seq);
    if (remove) {
      std::vector<int32_t> new_seq = seq;
      rechecked.clear();
      for (std::size_t ri = 0; ri < orbits.size() && remove; ++ri) {
        const Orbit& r = orbits[ri];
        if (!r.removed) continue;
        const bool uses = std::any_of(r.replacement.begin(), r.replacement.end(),
                                      [&](int32_t t) { return orbit_of[t] == oi; });
        if (!uses) continue;
        if (searchFor(r.rep, seq)) {
          rechecked.emplace_back(static_cast<int32_t>(ri), seq);
        } else {
          remove = false;
          ++rep.kept_by_recheck;
        }
      }
      if (remove) {
        o.removed = true;
        o.replacement = std::move(new_seq);
        for (auto& [ri, s] : rechecked) orbits[ri].replacement = std::move(s);
        ++rep.orbits_removed;
      }
    }
    if (!o.removed) absent[oi] = 0;
  }

  // Write back: members' replacements are the representative's mapped by the member's symmetry.
  std::vector<std::vector<int32_t>> trans_repl(T);
  for (const Orbit& o : orbits) {
    if (!o.removed) continue;
    for (std::size_t k = 0; k < o.members.size(); ++k) {
      const int32_t t = o.members[k];
      const int s = o.sym_of[k];
      P[trans_prim[t]].reduced_away = true;
      auto& out = P[trans_prim[t]].replaced_by;
      for (const int32_t u : o.replacement) out.push_back(trans_prim[image[static_cast<std::size_t>(u) * 8 + s]]);
      trans_repl[t] = out;
    }
  }
  for (const auto& [i, t] : duplicates) {
    P[i].reduced_away = true;
    P[i].replaced_by = P[trans_prim[t]].reduced_away ? trans_repl[t] : std::vector<int32_t>{trans_prim[t]};
  }

  // Figures.
  std::vector<int> before(static_cast<std::size_t>(H) * A, 0), after(before);
  for (const Primitive& p : P) {
    ++before[p.start_heading * A + p.start_alpha];
    if (!p.reduced_away) ++after[p.start_heading * A + p.start_alpha];
  }
  rep.primitives_after = static_cast<std::size_t>(std::count_if(P.begin(), P.end(), [](const Primitive& p) {
    return !p.reduced_away;
  }));
  rep.reduction_percent =
      P.empty() ? 0.0 : 100.0 * static_cast<double>(rep.primitives_before - rep.primitives_after) / P.size();
  rep.min_per_start_before = *std::min_element(before.begin(), before.end());
  rep.max_per_start_before = *std::max_element(before.begin(), before.end());
  rep.min_per_start_after = *std::min_element(after.begin(), after.end());
  rep.max_per_start_after = *std::max_element(after.begin(), after.end());
  rep.duplicates = duplicates.size();
  rep.orbits = orbits.size();
  rep.expanded = search.expanded_;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace g2t::factory
