#include "g2t/runtime/lattice_state.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace g2t::runtime {

namespace {
int32_t gridIndex(double v_m, double resolution_m, const char* name) {
  const double idx = std::round(v_m / resolution_m);
  if (!(std::abs(idx) <= kMaxGridIndex)) {
    std::ostringstream os;
    os << name << " = " << v_m << " m: grid index " << idx << " exceeds the lattice range +-" << kMaxGridIndex;
    throw std::invalid_argument(os.str());
  }
  return static_cast<int32_t>(idx);
}
}  // namespace

SnapResult snapToLattice(const schema::LatticeInfo& lattice, const ContinuousState& s) {
  const std::pair<const char*, double> fields[] = {
      {"x3", s.x3}, {"y3", s.y3}, {"theta3", s.theta3}, {"alpha_e", s.alpha_e}};
  for (const auto& [name, v] : fields) {
    if (!std::isfinite(v)) throw std::invalid_argument(std::string("snap: ") + name + " is not finite");
  }
  if (lattice.headingCount() == 0 || lattice.alphaCount() == 0) {
    throw std::invalid_argument("snap: the lattice has no headings or no alpha_e values");
  }
  if (!(lattice.resolution_m > 0.0)) {
    throw std::invalid_argument("snap: lattice resolution " + std::to_string(lattice.resolution_m) + " m is not positive");
  }
  SnapResult r;
  r.state.x = gridIndex(s.x3, lattice.resolution_m, "x3");
  r.state.y = gridIndex(s.y3, lattice.resolution_m, "y3");
  double best = 1e300;
  for (int k = 0; k < lattice.headingCount(); ++k) {
    const double e = std::remainder(lattice.heading_angles[k] - s.theta3, 2 * M_PI);
    if (std::abs(e) < std::abs(best)) {
      best = e;
      r.state.heading = static_cast<int16_t>(k);
    }
  }
  r.offsets.heading_rad = best;
  best = 1e300;
  for (int a = 0; a < lattice.alphaCount(); ++a) {
    const double e = lattice.alpha_e[a] - s.alpha_e;
    if (std::abs(e) < std::abs(best)) {
      best = e;
      r.state.alpha = static_cast<int16_t>(a);
    }
  }
  r.offsets.alpha_rad = best;
  r.offsets.position_m = std::hypot(r.state.x * lattice.resolution_m - s.x3, r.state.y * lattice.resolution_m - s.y3);
  return r;
}

ContinuousState toContinuous(const schema::LatticeInfo& lattice, const LatticeState& s) {
  return {s.x * lattice.resolution_m, s.y * lattice.resolution_m, lattice.heading_angles.at(s.heading),
          lattice.alpha_e.at(s.alpha)};
}

}  // namespace g2t::runtime
