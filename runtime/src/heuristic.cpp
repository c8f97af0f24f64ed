#include "g2t/runtime/heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace g2t::runtime {

EuclideanHeuristic::EuclideanHeuristic(double resolution_m, double backward_factor) {
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    throw std::invalid_argument("Euclidean heuristic: resolution " + std::to_string(resolution_m) +
                                " m must be positive");
  }
  if (!(std::isfinite(backward_factor) && backward_factor > 0.0)) {
    throw std::invalid_argument("Euclidean heuristic: backward_factor " + std::to_string(backward_factor) +
                                " must be positive");
  }
  scale_ = resolution_m * std::min(1.0, backward_factor);
}

EuclideanHeuristic::EuclideanHeuristic(const schema::Library& lib)
    : EuclideanHeuristic(lib.lattice.resolution_m, lib.cost.backward_factor) {}

double EuclideanHeuristic::estimate(const LatticeState& from, const LatticeState& goal) const {
  const double dx = static_cast<double>(goal.x) - from.x, dy = static_cast<double>(goal.y) - from.y;
  return scale_ * std::sqrt(dx * dx + dy * dy);
}

}  // namespace g2t::runtime
