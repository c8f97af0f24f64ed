// The D4-closure check of a primitive set; see symmetry_closure.hpp.
#include "symmetry_closure.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

#include "g2t/model/lattice.hpp"

namespace g2t::factory::detail {

TransitionKey transitionKeyOf(const schema::Primitive& p) {
  return {p.start_heading, p.start_alpha, p.end_heading, p.end_alpha, p.dx, p.dy, static_cast<int>(p.direction)};
}

std::vector<int32_t> d4Images(const std::vector<TransitionKey>& keys, const std::vector<double>& cost,
                              const schema::LatticeInfo& lattice, const std::string& who) {
  const int H = lattice.headingCount(), A = lattice.alphaCount();
  const auto syms = model::gridSymmetries();
  const std::vector<int> hmap = model::headingSymmetryTable(lattice.headingSet());
  std::vector<int32_t> image(keys.size() * 8);
  for (std::size_t t = 0; t < keys.size(); ++t) {
    const auto [sh, sa, eh, ea, dx, dy, dir] = keys[t];
    for (int s = 0; s < 8; ++s) {
      const bool r = syms[s].reflects();
      const model::GridVec d = syms[s].apply({dx, dy});
      const TransitionKey img{hmap[s * H + sh], r ? A - 1 - sa : sa, hmap[s * H + eh], r ? A - 1 - ea : ea, d.x, d.y, dir};
      const auto it = std::lower_bound(keys.begin(), keys.end(), img);
      const bool found = it != keys.end() && *it == img;
      const std::size_t j = static_cast<std::size_t>(it - keys.begin());
      if (!found || std::abs(cost[j] - cost[t]) > kSymmetryCostTol * std::max(1.0, cost[t])) {
        std::ostringstream os;
        os << who << ": the primitive set is not closed under grid symmetry " << s << ": transition (" << sh << ", " << sa
           << ") -> (" << dx << ", " << dy << ", " << eh << ", " << ea << "), direction " << dir
           << (found ? " has an image of a different cost" : " has no image");
        throw std::invalid_argument(os.str());
      }
      image[t * 8 + s] = static_cast<int32_t>(j);
    }
  }
  return image;
}

void requireD4Closed(const schema::Library& lib, const std::string& who) {
  std::map<TransitionKey, double> cheapest;
  for (const schema::Primitive& p : lib.primitives) {
    if (p.reduced_away) continue;
    auto [it, fresh] = cheapest.emplace(transitionKeyOf(p), p.cost);
    if (!fresh) it->second = std::min(it->second, p.cost);
  }
  std::vector<TransitionKey> keys;
  std::vector<double> cost;
  for (const auto& [k, c] : cheapest) {
    keys.push_back(k);
    cost.push_back(c);
  }
  d4Images(keys, cost, lib.lattice, who);
}

}  // namespace g2t::factory::detail
