#include "heuristic_table.hpp"


#include "g2t/model/lattice.hpp"
#include "reference.hpp"

namespace g2t::runtime::synth {

schema::HeuristicTable buildHeuristicTable(const PrimitiveSet& set, int radius, double cap) {
  const auto& L = set.lattice();
  const int H = L.headingCount(), A = L.alphaCount(), W = 2 * radius + 1;
  model::HeadingSet hs;
  hs.vectors = L.heading_vectors;
  hs.angles = L.heading_angles;
  std::vector<bool> covered(static_cast<std::size_t>(H) * A, false);
  schema::HeuristicTable t;
  t.radius_cells = radius;
  for (int h = 0; h < H; ++h) {
    for (int a = 0; a < A; ++a) {
      if (covered[h * A + a]) continue;
      t.start_heading.push_back(h);
      t.start_alpha.push_back(a);
      for (const auto& S : model::gridSymmetries()) {
        const int hm = model::mapHeading(hs, S, h), am = S.reflects() ? A - 1 - a : a;
        covered[hm * A + am] = true;
      }
    }
  }
  const std::size_t slab = static_cast<std::size_t>(W) * W * H * A;
  t.cost.assign(t.start_heading.size() * slab, static_cast<float>(cap));
  for (std::size_t s = 0; s < t.start_heading.size(); ++s) {
    const LatticeState st{0, 0, static_cast<int16_t>(t.start_heading[s]), static_cast<int16_t>(t.start_alpha[s])};
    const auto dist = dijkstraAll(set, st, [](const LatticeState&, uint32_t) { return true; }, 1 << 20, cap);
    for (const auto& [k, d] : dist) {
      const auto [x, y, h, a] = k;
      if (std::abs(x) > radius || std::abs(y) > radius) continue;
      t.cost[t.index(s, static_cast<std::size_t>(h) * A + a, static_cast<std::size_t>(H) * A, x, y)] = static_cast<float>(d);
    }
  }
  return t;
}

}  // namespace g2t::runtime::synth
