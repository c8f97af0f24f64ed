// Reading a solution back: the quadratic control of the transcription and the sampled states.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "g2t/factory/ocp/ocp.hpp"

namespace g2t::factory::ocp {

model::State<double> OcpResult::state(int j) const {
  if (j < 0 || j >= static_cast<int>(u.size())) throw std::out_of_range("sample index out of range");
  return Eigen::Map<const model::State<double>>(states.data() + model::kStateDim * j);
}

double controlAt(const OcpResult& r, double t) {
  const int N = r.intervals;
  if (N < 1 || static_cast<int>(r.u.size()) != 2 * N + 1 || !(r.T > 0.0)) {
    throw std::invalid_argument("controlAt: result holds no solution");
  }
  const double h = r.T / N;
  const double tc = std::clamp(t, 0.0, r.T);
  const int k = std::min(static_cast<int>(tc / h), N - 1);
  const double tau = tc / h - k;  // in [0, 1]
  const double ua = r.u[2 * k], um = r.u[2 * k + 1], ub = r.u[2 * k + 2];
  // Lagrange basis through tau = 0, 1/2, 1.
  return ua * (2 * tau - 1) * (tau - 1) + um * 4 * tau * (1 - tau) + ub * tau * (2 * tau - 1);
}

}  // namespace g2t::factory::ocp
