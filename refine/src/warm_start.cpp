#include "warm_start.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace g2t::refine::detail {

namespace {
std::size_t bracket(const std::vector<double>& t, double tau) {
  const auto it = std::upper_bound(t.begin(), t.end(), tau);
  const std::size_t i = static_cast<std::size_t>(it - t.begin());
  return std::clamp<std::size_t>(i == 0 ? 0 : i - 1, 0, t.size() - 2);
}
}  // namespace

StateArray LatticeSegment::stateAt(double tau) const {
  if (t.size() == 1) return x.front();
  const std::size_t i = bracket(t, tau);
  const double dt = t[i + 1] - t[i];
  const double f = dt > 0.0 ? std::clamp((tau - t[i]) / dt, 0.0, 1.0) : 0.0;
  StateArray r;
  for (int k = 0; k < 7; ++k) r[k] = x[i][k] + f * (x[i + 1][k] - x[i][k]);
  return r;
}

double LatticeSegment::controlAt(double tau) const {
  if (t.size() == 1) return u.front();
  const std::size_t i = bracket(t, tau);
  return u[i];
}

SteeringChain fitSteeringChain(const std::vector<double>& h, const std::vector<double>& alpha_ref,
                               const std::vector<double>& omega_ref, const std::vector<double>& u_ref, double alpha0,
                               double omega0, double alpha_goal, const std::vector<int>& zero_omega, double w_u) {
  const int N = static_cast<int>(h.size());
  // Variables, interleaved for a banded system: per interval k, (u_k, alpha_{k+1}, omega_{k+1}).
  // Rows: the two chain equations per interval, alpha_N = goal, omega = 0 at the listed nodes and at N.
  auto U = [](int k) { return 3 * k; };
  auto A = [](int node) { return 3 * (node - 1) + 1; };  // node >= 1
  auto W = [](int node) { return 3 * (node - 1) + 2; };
  const int n = 3 * N;
  std::vector<int> zero = zero_omega;
  zero.push_back(N);
  const int m = 2 * N + 1 + static_cast<int>(zero.size());
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + m);
  for (int k = 0; k < N; ++k) {
    t.emplace_back(U(k), U(k), w_u);
    rhs[U(k)] = w_u * u_ref[k];
    t.emplace_back(A(k + 1), A(k + 1), 1.0);
    rhs[A(k + 1)] = alpha_ref[k + 1];
    t.emplace_back(W(k + 1), W(k + 1), 1.0);
    rhs[W(k + 1)] = omega_ref[k + 1];
  }
  int row = n;
  auto put = [&](int r, int c, double v) { t.emplace_back(r, c, v), t.emplace_back(c, r, v); };
  for (int k = 0; k < N; ++k, row += 2) {
    // omega_{k+1} - omega_k - h u_k = 0;  alpha_{k+1} - alpha_k - h omega_k - h^2/2 u_k = 0
    put(row, W(k + 1), 1.0);
    put(row, U(k), -h[k]);
    put(row + 1, A(k + 1), 1.0);
    put(row + 1, U(k), -0.5 * h[k] * h[k]);
    if (k == 0) {
      rhs[row] = omega0;
      rhs[row + 1] = alpha0 + h[0] * omega0;
    } else {
      put(row, W(k), -1.0);
      put(row + 1, A(k), -1.0);
      put(row + 1, W(k), -h[k]);
    }
  }
  put(row, A(N), 1.0);
  rhs[row++] = alpha_goal;
  for (int node : zero) {
    if (node < 1 || node > N) throw std::invalid_argument("refine: steering chain node out of range");
    put(row++, W(node), 1.0);
  }
  for (int r = n; r < n + m; ++r) t.emplace_back(r, r, -1e-10);  // quasi-definite: LDL^T needs no pivoting
  Eigen::SparseMatrix<double> K(n + m, n + m);
  K.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(K);
  if (ldlt.info() != Eigen::Success) throw std::runtime_error("refine: the steering-chain fit could not be factorised");
  const Eigen::VectorXd z = ldlt.solve(rhs);
  SteeringChain c;
  c.alpha.assign(1, alpha0);
  c.omega.assign(1, omega0);
  for (int k = 0; k < N; ++k) {
    c.u.push_back(z[U(k)]);
    c.alpha.push_back(z[A(k + 1)]);
    c.omega.push_back(z[W(k + 1)]);
  }
  return c;
}

std::vector<LatticeSegment> latticeSegments(const schema::Library& lib, const std::vector<runtime::PlannedMotion>& motions) {
  if (motions.empty()) throw std::invalid_argument("refine: the lattice plan has no motions");
  std::vector<LatticeSegment> segs;
  const double r = lib.lattice.resolution_m;
  double theta_prev = 0.0;
  bool first = true;
  for (const runtime::PlannedMotion& pm : motions) {
    if (pm.primitive < 0 || static_cast<std::size_t>(pm.primitive) >= lib.primitives.size()) {
      throw std::invalid_argument("refine: primitive index " + std::to_string(pm.primitive) + " out of range");
    }
    const schema::Primitive& p = schema::withSamples(lib, static_cast<std::size_t>(pm.primitive));
    const int dir = static_cast<int>(p.direction);
    if (segs.empty() || segs.back().direction != dir) {
      segs.push_back({});
      segs.back().direction = dir;
    }
    LatticeSegment& s = segs.back();
    const double t0 = s.t.empty() ? 0.0 : s.t.back();
    const double shift = first ? 0.0 : theta_prev - p.state(0, 2) - std::remainder(theta_prev - p.state(0, 2), 2 * M_PI);
    for (std::size_t i = 0; i < p.samples(); ++i) {
      if (!s.t.empty() && i == 0) continue;  // the previous primitive's last sample is this one's first
      StateArray x;
      for (int k = 0; k < 7; ++k) x[k] = p.state(i, k);
      x[0] += pm.from.x * r;
      x[1] += pm.from.y * r;
      x[2] += shift;
      s.t.push_back(t0 + p.t[i]);
      s.x.push_back(x);
      s.u.push_back(p.u[i]);
    }
    theta_prev = s.x.back()[2];
    first = false;
  }
  return segs;
}

}  // namespace g2t::refine::detail
