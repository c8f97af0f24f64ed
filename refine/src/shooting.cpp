#include "shooting.hpp"

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include <algorithm>
#include <cmath>
#include <limits>

#include "g2t/model/integrate.hpp"
#include "g2t/model/kinematics.hpp"

namespace g2t::refine::detail {

namespace {
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 8, 1>>;  // 7 states + u
using Mat7 = Eigen::Matrix<double, 7, 7>;
using Vec7 = Eigen::Matrix<double, 7, 1>;

/// One interval: end state, d end / d start (A) and d end / d u (B).
void integrateInterval(const model::Geometry& g, const Vec7& x0, const ShootingPiece& p, double substep, Vec7* x1,
                       Mat7* A, Vec7* B) {
  model::State<AD> x;
  for (int i = 0; i < 7; ++i) x[i] = AD(x0[i], 8, i);
  const AD u(p.u, 8, 7);
  const int n = std::max(1, static_cast<int>(std::ceil(p.duration_m / substep)));
  const double h = p.duration_m / n;
  const double v = p.direction;
  auto axpy = [](const model::State<AD>& a, double f, const model::State<AD>& b) {
    model::State<AD> r;
    for (int i = 0; i < 7; ++i) r[i] = a[i] + f * b[i];
    return r;
  };
  for (int s = 0; s < n; ++s) {
    const model::State<AD> k1 = model::stateRate<AD>(g, x, u, v);
    const model::State<AD> k2 = model::stateRate<AD>(g, axpy(x, 0.5 * h, k1), u, v);
    const model::State<AD> k3 = model::stateRate<AD>(g, axpy(x, 0.5 * h, k2), u, v);
    const model::State<AD> k4 = model::stateRate<AD>(g, axpy(x, h, k3), u, v);
    for (int i = 0; i < 7; ++i) x[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  }
  for (int i = 0; i < 7; ++i) {
    (*x1)[i] = x[i].value();
    for (int j = 0; j < 7; ++j) (*A)(i, j) = x[i].derivatives()[j];
    (*B)[i] = x[i].derivatives()[7];
  }
}
/// One interval without sensitivities (the same RK4 steps as the refiner's final re-simulation); appends
/// the state after every substep to `states` if given.
Vec7 integrateValue(const model::Geometry& g, const Vec7& x0, const ShootingPiece& p, double substep,
                    std::vector<std::array<double, 7>>* states) {
  const int n = std::max(1, static_cast<int>(std::ceil(p.duration_m / substep)));
  const double h = p.duration_m / n;
  const double u = p.u;
  model::State<double> x = x0;
  for (int s = 0; s < n; ++s) {
    x = model::rk4Step(g, x, s * h, h, p.direction, [u](double) { return u; });
    if (states) states->push_back({x[0], x[1], x[2], x[3], x[4], x[5], x[6]});
  }
  return x;
}
}  // namespace

int correctByShooting(const model::Geometry& g, const std::array<double, 7>& start, const std::array<double, 7>& goal,
                      double substep_m, int max_steps, double tolerance, std::vector<ShootingPiece>& pieces,
                      double* residual, std::vector<std::array<double, 7>>* states) {
  const int N = static_cast<int>(pieces.size());
  std::vector<int> switch_at;  // piece index after which omega must vanish
  for (int k = 0; k < N; ++k)
    if (pieces[k].switch_after) switch_at.push_back(k);
  const int rows = 7 + static_cast<int>(switch_at.size());
  std::vector<Mat7> A(N);
  std::vector<Vec7> B(N);
  Eigen::MatrixXd J;
  Eigen::LDLT<Eigen::MatrixXd> JJt;
  auto integrate = [&](Eigen::VectorXd* r) {
    Vec7 x = Eigen::Map<const Vec7>(start.data());
    int sw = 0;
    if (states) states->clear();
    for (int k = 0; k < N; ++k) {
      x = integrateValue(g, x, pieces[k], substep_m, states);
      if (pieces[k].switch_after) (*r)[7 + sw++] = x[6];
    }
    for (int i = 0; i < 7; ++i) (*r)[i] = x[i] - goal[i];
    (*r)[2] = std::remainder((*r)[2], 2 * M_PI);
  };
  constexpr double kSensitivityStride = 3.0;  // see the chord iterations below
  auto linearise = [&]() {
    Vec7 x = Eigen::Map<const Vec7>(start.data());
    for (int k = 0; k < N; ++k) {
      Vec7 x1;
      integrateInterval(g, x, pieces[k], kSensitivityStride * substep_m, &x1, &A[k], &B[k]);
      x = x1;
    }
    // Jacobian of r w.r.t. u: end rows by the backward product of the interval sensitivities; omega at
    // a switch is linear in u (omega' = u): d omega / d u_k = duration_k for the pieces before it.
    J = Eigen::MatrixXd::Zero(rows, N);
    Mat7 P = Mat7::Identity();
    for (int k = N - 1; k >= 0; --k) {
      J.block<7, 1>(0, k) = P * B[k];
      P = P * A[k];
    }
    for (std::size_t s = 0; s < switch_at.size(); ++s)
      for (int k = 0; k <= switch_at[s]; ++k) J(7 + static_cast<int>(s), k) = pieces[k].duration_m;
    JJt.compute(J * J.transpose());
  };
  // Chord iterations: the residual is always re-integrated with the given substep (the same RK4 steps as
  // the refiner's final re-simulation); the Jacobian (forward AD, ~8x the cost of a plain integration) is
  // computed at the first point and again only after a step that reduced the residual by less than 10x,
  // with substeps kSensitivityStride times longer (its O(h^4) error only slows the chord steps slightly).
  // A trial whose residual (2-norm) exceeds the accepted point's is rejected: back to the accepted u,
  // re-linearised there if its Jacobian was an older one, else the step halved (backward driving is
  // unstable, so on a long reversing segment a full step can jack-knife the path).
  bool have_jacobian = false, jacobian_fresh = false;
  double last = std::numeric_limits<double>::infinity();  // inf-norm residual at the last linearisation
  double accepted = std::numeric_limits<double>::infinity();  // 2-norm residual at u_acc
  double accepted_inf = accepted;
  double scale = 1.0;
  Eigen::VectorXd r(rows), r_acc(rows), du;
  std::vector<double> u_acc(N);
  int steps = 0;
  for (;; ++steps) {
    integrate(&r);
    *residual = r.lpNorm<Eigen::Infinity>();
    if (*residual <= tolerance || (steps == 0 && !r.allFinite())) break;
    if (r.allFinite() && r.norm() < accepted) {
      accepted = r.norm();
      accepted_inf = *residual;
      r_acc = r;
      for (int k = 0; k < N; ++k) u_acc[k] = pieces[k].u;
      if (steps >= max_steps) break;
      jacobian_fresh = !have_jacobian || *residual > 0.1 * last;
      if (jacobian_fresh) {
        linearise();
        have_jacobian = true;
        last = *residual;
      }
      scale = std::min(1.0, 2.0 * scale);
    } else {
      for (int k = 0; k < N; ++k) pieces[k].u = u_acc[k];
      if (steps >= max_steps) {  // hand back the accepted point and its integration
        integrate(&r);
        *residual = accepted_inf;
        break;
      }
      if (!jacobian_fresh) {
        linearise();
        jacobian_fresh = true;
        last = accepted_inf;
        scale = 1.0;
      } else {
        scale *= 0.5;
      }
    }
    du = -scale * (J.transpose() * JJt.solve(r_acc));
    if (!du.allFinite()) {  // (pieces hold u_acc)
      integrate(&r);
      *residual = r.lpNorm<Eigen::Infinity>();
      break;
    }
    for (int k = 0; k < N; ++k) pieces[k].u = u_acc[k] + du[k];
  }
  return steps;
}

}  // namespace g2t::refine::detail
