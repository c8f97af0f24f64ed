#include "transcription.hpp"

#include <unsupported/Eigen/AutoDiff>

#include <cstring>
#include <stdexcept>

#include "g2t/model/body_poses.hpp"
#include "g2t/model/kinematics.hpp"
#include "jet.hpp"

namespace g2t::refine::detail {

namespace {
using Eigen::VectorXd;
using AD6 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 6, 1>>;
using AD5 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 5, 1>>;
using AD4 = Eigen::AutoDiffScalar<Eigen::Matrix<double, 4, 1>>;

/// Trailer axle speed per unit truck speed, signed (eq. 1a-b without |.|; positive inside the bounds).
template <typename T> T trailerSpeedSigned(const model::Geometry& g, const T& beta3, const T& beta2, const T& alpha) {
  using std::cos;
  using std::tan;
  return cos(beta3) * cos(beta2) * (T(1.0) + g.M1 / g.L1 * tan(beta2) * tan(alpha));
}

/// F = stateRate at a point: z = (theta3, beta3, beta2, alpha, omega), u, speed v. x3, y3 do not enter.
template <typename T> model::State<T> rates(const model::Geometry& g, const T* z, const T& u, double v) {
  model::State<T> x;
  x << T(0.0), T(0.0), z[0], z[1], z[2], z[3], z[4];
  return model::stateRate<T>(g, x, u, v);
}

/// The three bodies' poses at one configuration, and their headings' cos / sin (each on first use): shared
/// by the corner rows of one point.
template <typename T> struct BodyFrames {
  model::BodyPoses<T> b;
  bool have[3] = {false, false, false};
  T c[3], s[3];
};

/// A body corner's coordinate in a box frame, for the bodies' frames f at pose (x3, y3, theta3, beta3, beta2).
template <typename T> T cornerCoordinate(const model::VehicleParams& veh, const CornerRow& r, BodyFrames<T>& f) {
  using std::cos;
  using std::sin;
  const model::BodyRect* rect[3] = {&veh.footprint.trailer, &veh.footprint.dolly, &veh.footprint.truck};
  const model::Point<T>* origin[3] = {&f.b.trailer_axle, &f.b.dolly_axle, &f.b.truck_rear_axle};
  const T* heading[3] = {&f.b.theta3, &f.b.theta2, &f.b.theta1};
  if (!f.have[r.body]) {
    f.c[r.body] = cos(*heading[r.body]);
    f.s[r.body] = sin(*heading[r.body]);
    f.have[r.body] = true;
  }
  const model::BodyRect& R = *rect[r.body];
  const double hw = 0.5 * R.width;
  const double lx = (r.corner == 1 || r.corner == 2) ? R.x_max : R.x_min;
  const double ly = (r.corner >= 2) ? hw : -hw;
  const T& c = f.c[r.body];
  const T& s = f.s[r.body];
  const T wx = origin[r.body]->x + c * lx - s * ly - r.ox;
  const T wy = origin[r.body]->y + s * lx + c * ly - r.oy;
  const double cp = std::cos(r.psi), sp = std::sin(r.psi);
  return r.axis == 0 ? T(cp * wx + sp * wy) : T(-sp * wx + cp * wy);
}

template <typename T>
BodyFrames<T> bodyFrames(const model::VehicleParams& veh, const T& x3, const T& y3, const T& th, const T& b3, const T& b2) {
  BodyFrames<T> f;
  f.b = model::bodyPoses<T>(veh.geometry, x3, y3, th, b3, b2);
  return f;
}

template <typename T>
T cornerCoordinate(const model::VehicleParams& veh, const CornerRow& r, const T& x3, const T& y3, const T& th,
                   const T& b3, const T& b2) {
  BodyFrames<T> f = bodyFrames<T>(veh, x3, y3, th, b3, b2);
  return cornerCoordinate<T>(veh, r, f);
}

constexpr double kSimpson[3] = {1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0};
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

Transcription::Transcription(OcpData data) : d_(std::move(data)) {
  for (std::size_t j = 0; j < d_.segments.size(); ++j) {
    if (d_.segments[j].intervals < 1) throw std::invalid_argument("refine: a segment needs at least one interval");
    for (int k = 0; k < d_.segments[j].intervals; ++k) seg_of_.push_back(static_cast<int>(j));
    N_ += d_.segments[j].intervals;
    if (j + 1 < d_.segments.size()) switch_nodes_.push_back(N_);
  }
  if (static_cast<int>(d_.alpha_bound.size()) != 2 * N_ + 1) throw std::invalid_argument("refine: alpha bounds per point");
  if (!d_.xy_ref.empty() && (static_cast<int>(d_.xy_ref.size()) != 2 * (2 * N_ + 1) || d_.trust_m.size() * 2 != d_.xy_ref.size()))
    throw std::invalid_argument("refine: the trust region needs 2 references and 1 half-width per point");
  corners_at_.assign(2 * N_ + 1, {});
  for (std::size_t r = 0; r < d_.corners.size(); ++r) corners_at_.at(d_.corners[r].point).push_back(static_cast<int>(r));
  probeSparsity();
  buildStructure();
}

void Transcription::probeSparsity() {
  // Derivatives that vanish at two generic points vanish identically (the model is analytic); x3, y3 do
  // not enter the rates (rates() leaves them out).
  const double points[2][6] = {{0.3, 0.2, -0.15, 0.1, 0.05, 0.02}, {-1.1, -0.4, 0.35, -0.3, -0.2, -0.1}};
  const model::Geometry& g = d_.vehicle.geometry;
  for (const auto& pt : points) {
    AD6 z[5];
    for (int a = 0; a < 5; ++a) z[a] = AD6(pt[a], 6, a);
    const model::State<AD6> r = rates<AD6>(g, z, AD6(pt[5], 6, 5), 1.0);
    for (int i = 0; i < 7; ++i) {
      for (int a = 0; a < 5; ++a) rate_dep_[i][2 + a] = rate_dep_[i][2 + a] || r(i).derivatives()[a] != 0.0;
      rate_dep_u_[i] = rate_dep_u_[i] || r(i).derivatives()[5] != 0.0;
    }
    for (int body = 0; body < 3; ++body) {
      for (int axis = 0; axis < 2; ++axis) {
        const CornerRow row{0, body, 1, axis, 0.7, -0.4, 0.9, 0.0, 0.0};
        AD5 p[5];
        for (int a = 0; a < 5; ++a) p[a] = AD5(a < 2 ? 10.0 * pt[a] : pt[a - 2], 5, a);
        const AD5 v = cornerCoordinate<AD5>(d_.vehicle, row, p[0], p[1], p[2], p[3], p[4]);
        for (int a = 0; a < 5; ++a) corner_dep_[body][a] = corner_dep_[body][a] || v.derivatives()[a] != 0.0;
      }
    }
  }
}

void Transcription::buildStructure() {
  NlpStructure& s = s_;
  const int nseg = static_cast<int>(d_.segments.size());
  s.n = 15 * N_ + 7 + nseg + static_cast<int>(d_.corners.size());
  corner_row0_ = 7 + 14 * N_ + 7 + static_cast<int>(switch_nodes_.size());
  s.m = corner_row0_ + static_cast<int>(d_.corners.size());
  s.xl = VectorXd::Constant(s.n, -kInf);
  s.xu = VectorXd::Constant(s.n, kInf);
  const model::Limits& L = d_.vehicle.limits;
  for (int p = 1; p < 2 * N_; ++p) {  // nodes 0 and N are fixed by equalities
    const int o = pointOffset(p);
    s.xl[o + 3] = -d_.beta3_bound, s.xu[o + 3] = d_.beta3_bound;
    s.xl[o + 4] = -d_.beta2_bound, s.xu[o + 4] = d_.beta2_bound;
    s.xl[o + 5] = -d_.alpha_bound[p], s.xu[o + 5] = d_.alpha_bound[p];
    s.xl[o + 6] = -L.omega_max, s.xu[o + 6] = L.omega_max;
    if (!d_.xy_ref.empty()) {
      for (int a = 0; a < 2; ++a) {
        s.xl[o + a] = d_.xy_ref[2 * p + a] - d_.trust_m[p];
        s.xu[o + a] = d_.xy_ref[2 * p + a] + d_.trust_m[p];
      }
    }
  }
  for (int k = 0; k < N_; ++k) s.xl[uOffset(k)] = -L.u_max, s.xu[uOffset(k)] = L.u_max;
  for (int j = 0; j < nseg; ++j) s.xl[hOffset(j)] = d_.segments[j].h_lo, s.xu[hOffset(j)] = d_.segments[j].h_hi;
  for (std::size_t r = 0; r < d_.corners.size(); ++r) {
    s.xl[slackOffset(static_cast<int>(r))] = d_.corners[r].lo;
    s.xu[slackOffset(static_cast<int>(r))] = d_.corners[r].hi;
  }
  for (int i = 0; i < 7; ++i) {
    node_cols_[i].clear(), rate_cols_[i].clear();
    for (int j = 0; j < 7; ++j) {
      if (j == i || rate_dep_[i][j]) node_cols_[i].push_back(j);
      if (rate_dep_[i][j]) rate_cols_[i].push_back(j);
    }
  }
  auto J = [&](int r, int c) { s.jac_row.push_back(r), s.jac_col.push_back(c); };
  for (int i = 0; i < 7; ++i) J(i, i);
  for (int k = 0; k < N_; ++k) {
    const int o0 = 15 * k, om = 15 * k + 7, o1 = 15 * (k + 1), ou = uOffset(k), oh = hOffset(seg_of_[k]);
    // Collocation row i: x_k, x_{k+1} (identity and F), m_k (F); midpoint row i: x_k, x_{k+1} (identity
    // and F), m_k (identity). constraints() writes the values in this order.
    for (int blk = 0; blk < 2; ++blk) {
      for (int i = 0; i < 7; ++i) {
        const int r = 7 + 14 * k + 7 * blk + i;
        for (int j = 0; j < 7; ++j)
          if (j == i || rate_dep_[i][j]) J(r, o0 + j);
        for (int j = 0; j < 7; ++j)
          if (blk == 0 ? rate_dep_[i][j] : j == i) J(r, om + j);
        for (int j = 0; j < 7; ++j)
          if (j == i || rate_dep_[i][j]) J(r, o1 + j);
        if (rate_dep_u_[i]) J(r, ou);
        J(r, oh);
      }
    }
  }
  jac_per_interval_ = static_cast<int>(s.jac_row.size() - 7) / N_;
  for (int i = 0; i < 7; ++i) J(7 + 14 * N_ + i, 15 * N_ + i);
  for (std::size_t q = 0; q < switch_nodes_.size(); ++q) J(7 + 14 * N_ + 7 + static_cast<int>(q), 15 * switch_nodes_[q] + 6);
  corner_jac_pos_.resize(d_.corners.size());
  for (std::size_t r = 0; r < d_.corners.size(); ++r) {
    const int o = pointOffset(d_.corners[r].point);
    corner_jac_pos_[r] = static_cast<int>(s.jac_row.size());
    for (int j = 0; j < 5; ++j)
      if (corner_dep_[d_.corners[r].body][j]) J(corner_row0_ + static_cast<int>(r), o + j);
    J(corner_row0_ + static_cast<int>(r), slackOffset(static_cast<int>(r)));
  }
  auto H = [&](int a, int b) { s.hess_row.push_back(std::min(a, b)), s.hess_col.push_back(std::max(a, b)); };
  for (int k = 0; k < N_; ++k) {
    for (int P = 0; P < 3; ++P) {
      const int o = P == 0 ? 15 * k : P == 1 ? 15 * k + 7 : 15 * (k + 1);
      const int idx[7] = {o + 2, o + 3, o + 4, o + 5, o + 6, uOffset(k), hOffset(seg_of_[k])};
      // The entries hessian() writes (its Hm): (theta3, beta3, beta2, alpha) among themselves and with h;
      // omega with itself and h; u with itself (midpoints) and h.
      for (int a = 0; a < 4; ++a)
        for (int b = a; b < 4; ++b) H(idx[a], idx[b]);
      for (int a = 0; a < 4; ++a) H(idx[a], idx[6]);
      H(idx[4], idx[4]);
      H(idx[4], idx[6]);
      if (P == 1) H(idx[5], idx[5]);
      H(idx[5], idx[6]);
    }
  }
  for (int p = 0; p <= 2 * N_; ++p) {
    if (corners_at_[p].empty()) continue;
    const int o = pointOffset(p);
    for (int a = 2; a < 5; ++a)
      for (int b = a; b < 5; ++b) H(o + a, o + b);
  }
}

namespace {
/// Whether `cache` holds exactly the first `n` entries of x (bitwise: the cached values are those of x).
bool holds(const VectorXd& cache, const VectorXd& x, int n) {
  return cache.size() == n && std::memcmp(cache.data(), x.data(), sizeof(double) * n) == 0;
}
}  // namespace

const std::vector<Transcription::PointValues>& Transcription::valuesAt(const VectorXd& x, bool derivatives) {
  const int n = 15 * N_ + 7;
  if (holds(derivatives ? grads_x_ : values_x_, x, n) || holds(grads_x_, x, n)) return values_;
  values_.resize(2 * N_ + 1);
  const model::Geometry& g = d_.vehicle.geometry;
  for (int p = 0; p <= 2 * N_; ++p) {
    const int o = pointOffset(p);
    PointValues& pv = values_[p];
    if (derivatives) {
      AD4 z[4];
      for (int a = 0; a < 4; ++a) z[a] = AD4(x[o + 2 + a], 4, a);
      AD4 speed;
      const model::Pose<AD4> pose(AD4(0.0), AD4(0.0), z[0], z[1], z[2]);
      const model::Pose<AD4> f = model::poseRate<AD4>(g, pose, z[3], 1.0, &speed);
      for (int i = 0; i < 5; ++i) {
        pv.f[i] = f(i).value();
        for (int a = 0; a < 4; ++a) pv.df[i][a] = f(i).derivatives()[a];
      }
      pv.speed = speed.value();
      for (int a = 0; a < 4; ++a) pv.dspeed[a] = speed.derivatives()[a];
    } else {
      const model::Pose<double> pose(0.0, 0.0, x[o + 2], x[o + 3], x[o + 4]);
      const model::Pose<double> f = model::poseRate<double>(g, pose, x[o + 5], 1.0, &pv.speed);
      for (int i = 0; i < 5; ++i) pv.f[i] = f(i);
    }
  }
  values_x_ = x.head(n);
  if (derivatives) grads_x_ = values_x_;
  else grads_x_.resize(0);
  return values_;
}

const std::vector<Transcription::PointJets>& Transcription::jetsAt(const VectorXd& x) {
  using J4 = Jet<4>;
  using J3 = Jet<3>;
  const int n = 15 * N_ + 7;
  if (holds(jets_x_, x, n)) return jets_;
  jets_.resize(2 * N_ + 1);
  for (int p = 0; p <= 2 * N_; ++p) {
    // theta3 enters only x3' = speed cos(theta3) and y3' = speed sin(theta3): everything else is taken
    // with jets in (beta3, beta2, alpha) and lifted; the products with cos / sin(theta3) in all four.
    // The same operations as jets in all four minus those on zero entries: the same values.
    const int o = pointOffset(p);
    J3 z[3];
    for (int a = 0; a < 3; ++a) z[a] = J3::variable(x[o + 3 + a], a);
    model::Pose<J3> pose;
    pose << J3(0.0), J3(0.0), J3(x[o + 2]), z[0], z[1];
    J3 speed;
    const model::Pose<J3> f = model::poseRate<J3>(d_.vehicle.geometry, pose, z[2], 1.0, &speed);
    PointJets& pj = jets_[p];
    pj.speed = liftFrom1(speed);
    for (int i = 2; i < 5; ++i) pj.f[i] = liftFrom1(f(i));
    const J4 th = J4::variable(x[o + 2], 0);
    pj.f[0] = pj.speed * cos(th);
    pj.f[1] = pj.speed * sin(th);
  }
  jets_x_ = x.head(n);
  return jets_;
}

double Transcription::objective(const VectorXd& x, VectorXd* grad) {
  // Per point: h (c (factor speed + w_omega omega^2) + w_u u^2 [midpoints]); its gradient from the speed's jet.
  double f = 0.0;
  if (grad) grad->setZero(s_.n);
  const std::vector<PointValues>& pv = valuesAt(x, grad != nullptr);
  for (int k = 0; k < N_; ++k) {
    const Segment& sg = d_.segments[seg_of_[k]];
    const int oh = hOffset(seg_of_[k]), ou = uOffset(k);
    const double h = x[oh], u = x[ou];
    for (int P = 0; P < 3; ++P) {
      const int p = 2 * k + P, o = pointOffset(p);
      const double c = kSimpson[P], omega = x[o + 6], wu = P == 1 ? d_.w_u : 0.0;
      const double sum = c * (sg.factor * pv[p].speed + d_.w_omega * omega * omega) + wu * u * u;
      f += h * sum;
      if (!grad) continue;
      // (products in the order of forward AD through h * sum, which this replaced: same bits)
      for (int a = 1; a < 4; ++a) (*grad)[o + 2 + a] += (c * (sg.factor * pv[p].dspeed[a])) * h;  // not on theta3
      (*grad)[o + 6] += (c * (2.0 * (d_.w_omega * omega))) * h;
      (*grad)[ou] += (2.0 * (wu * u)) * h;
      (*grad)[oh] += sum;
    }
  }
  return f;
}

double Transcription::plannerCost(const VectorXd& x) const {
  double cost = 0.0;
  const model::Geometry& g = d_.vehicle.geometry;
  for (int k = 0; k < N_; ++k) {
    const Segment& sg = d_.segments[seg_of_[k]];
    const double h = x[hOffset(seg_of_[k])];
    for (int P = 0; P < 3; ++P) {
      const int o = P == 0 ? 15 * k : P == 1 ? 15 * k + 7 : 15 * (k + 1);
      cost += sg.factor * h * kSimpson[P] * std::abs(trailerSpeedSigned<double>(g, x[o + 3], x[o + 4], x[o + 5]));
    }
  }
  return cost;
}

void Transcription::constraints(const VectorXd& x, VectorXd& c, std::vector<double>* jac) {
  c.setZero(s_.m);
  std::size_t q = 0;
  auto put = [&](double v) {
    if (jac) (*jac)[q++] = v;
  };
  for (int i = 0; i < 7; ++i) {
    c[i] = x[i] - d_.start[i];
    put(1.0);
  }
  const std::vector<PointValues>& pv = valuesAt(x, jac != nullptr);
  for (int k = 0; k < N_; ++k) {
    const Segment& sg = d_.segments[seg_of_[k]];
    const int o[3] = {15 * k, 15 * k + 7, 15 * (k + 1)};
    const double h = x[hOffset(seg_of_[k])], u = x[uOffset(k)];
    // F = stateRate(., u, v) = (v f, omega, u).
    double F[3][7];
    for (int P = 0; P < 3; ++P) {
      for (int i = 0; i < 5; ++i) F[P][i] = sg.v * pv[2 * k + P].f[i];
      F[P][5] = x[o[P] + 6];
      F[P][6] = u;
    }
    const int rc = 7 + 14 * k, rm = rc + 7;
    for (int i = 0; i < 7; ++i) {
      const double Fs = F[0][i] + 4.0 * F[1][i] + F[2][i], Fd = F[0][i] - F[2][i];
      c[rc + i] = x[o[2] + i] - x[o[0] + i] - h / 6.0 * Fs;
      c[rm + i] = x[o[1] + i] - 0.5 * (x[o[0] + i] + x[o[2] + i]) - h / 8.0 * Fd;
    }
    if (jac) putIntervalJacobian(k, sg.v, h, F, pv, jac->data() + q), q += jac_per_interval_;
  }
  const int rg = 7 + 14 * N_;
  for (int i = 0; i < 7; ++i) {
    c[rg + i] = x[15 * N_ + i] - d_.goal[i];
    put(1.0);
  }
  for (std::size_t w = 0; w < switch_nodes_.size(); ++w) {
    c[rg + 7 + static_cast<int>(w)] = x[15 * switch_nodes_[w] + 6];
    put(1.0);
  }
  for (int p = 0; p <= 2 * N_; ++p) {  // corner rows, point by point (one set of body frames each)
    if (corners_at_[p].empty()) continue;
    const int o = pointOffset(p);
    if (jac) {
      AD5 z[5];
      for (int a = 0; a < 5; ++a) z[a] = AD5(x[o + a], 5, a);
      BodyFrames<AD5> f = bodyFrames<AD5>(d_.vehicle, z[0], z[1], z[2], z[3], z[4]);
      for (int r : corners_at_[p]) {
        const CornerRow& row = d_.corners[r];
        const AD5 v = cornerCoordinate<AD5>(d_.vehicle, row, f);
        c[corner_row0_ + r] = v.value() - x[slackOffset(r)];
        double* out = jac->data() + corner_jac_pos_[r];
        for (int a = 0; a < 5; ++a)
          if (corner_dep_[row.body][a]) *out++ = v.derivatives()[a];
        *out = -1.0;
      }
    } else {
      BodyFrames<double> f = bodyFrames<double>(d_.vehicle, x[o], x[o + 1], x[o + 2], x[o + 3], x[o + 4]);
      for (int r : corners_at_[p])
        c[corner_row0_ + r] = cornerCoordinate<double>(d_.vehicle, d_.corners[r], f) - x[slackOffset(r)];
    }
  }
}

void Transcription::putIntervalJacobian(int k, double v, double h, const double (*F)[7],
                                        const std::vector<PointValues>& pv, double* out) const {
  // dF[P][row][state column] = d stateRate / d state at point P (pose rows: v df; alpha' = omega);
  // dFu: the u derivative (omega' = u). Written in the structure's order (buildStructure).
  double dF[3][7][7], dFu[3][7];
  for (int P = 0; P < 3; ++P) {
    const PointValues& p = pv[2 * k + P];
    for (int i = 0; i < 7; ++i) {
      for (int j = 0; j < 7; ++j) dF[P][i][j] = 0.0;
      dFu[P][i] = 0.0;
    }
    for (int i = 0; i < 5; ++i)
      for (int a = 0; a < 4; ++a) dF[P][i][2 + a] = v * p.df[i][a];
    dF[P][5][6] = 1.0;
    dFu[P][6] = 1.0;
  }
  for (int i = 0; i < 7; ++i) {
    const double Fs = F[0][i] + 4.0 * F[1][i] + F[2][i];
    for (int j : node_cols_[i]) *out++ = (i == j ? -1.0 : 0.0) - h / 6.0 * dF[0][i][j];
    for (int j : rate_cols_[i]) *out++ = -4.0 * h / 6.0 * dF[1][i][j];
    for (int j : node_cols_[i]) *out++ = (i == j ? 1.0 : 0.0) - h / 6.0 * dF[2][i][j];
    if (rate_dep_u_[i]) *out++ = -h / 6.0 * (dFu[0][i] + 4.0 * dFu[1][i] + dFu[2][i]);
    *out++ = -Fs / 6.0;
  }
  for (int i = 0; i < 7; ++i) {
    const double Fd = F[0][i] - F[2][i];
    for (int j : node_cols_[i]) *out++ = (i == j ? -0.5 : 0.0) - h / 8.0 * dF[0][i][j];
    *out++ = 1.0;
    for (int j : node_cols_[i]) *out++ = (i == j ? -0.5 : 0.0) + h / 8.0 * dF[2][i][j];
    if (rate_dep_u_[i]) *out++ = -h / 8.0 * (dFu[0][i] - dFu[2][i]);
    *out++ = -Fd / 8.0;
  }
}

void Transcription::fillSlacks(VectorXd& x) const {
  for (std::size_t r = 0; r < d_.corners.size(); ++r) {
    const int o = pointOffset(d_.corners[r].point);
    x[slackOffset(static_cast<int>(r))] =
        cornerCoordinate<double>(d_.vehicle, d_.corners[r], x[o], x[o + 1], x[o + 2], x[o + 3], x[o + 4]);
  }
}

void Transcription::hessian(const VectorXd& x, const VectorXd& y, std::vector<double>& values) {
  using J4 = Jet<4>;
  using J3 = Jet<3>;
  std::size_t q_ = 0;
  const std::vector<PointJets>& jets = jetsAt(x);
  for (int k = 0; k < N_; ++k) {
    const Segment& sg = d_.segments[seg_of_[k]];
    const int rc = 7 + 14 * k, rm = rc + 7;
    double w[3][7];
    for (int i = 0; i < 7; ++i) {
      w[0][i] = -y[rc + i] / 6.0 - y[rm + i] / 8.0;
      w[1][i] = -4.0 * y[rc + i] / 6.0;
      w[2][i] = -y[rc + i] / 6.0 + y[rm + i] / 8.0;
    }
    const double h = x[hOffset(seg_of_[k])], u = x[uOffset(k)];
    for (int P = 0; P < 3; ++P) {
      // psi = h (q(theta3, beta3, beta2, alpha) + w5 omega + w6 u + c w_omega omega^2) + [mid] h w_u u^2 with
      // q = sum_{i<5} w_i F_i + c factor speed: only q is nonlinear, its jet has four variables.
      const int o = P == 0 ? 15 * k : P == 1 ? 15 * k + 7 : 15 * (k + 1);
      const PointJets& J = jets[2 * k + P];
      // F_i = v f_i, and w (v f) = (w v) f exactly for v = +-1.
      J4 q = (kSimpson[P] * sg.factor) * J.speed;
      for (int i : {2, 3, 4, 0, 1}) addScaled(q, w[P][i] * sg.v, J.f[i]);
      const double c = kSimpson[P], omega = x[o + 6], wu = P == 1 ? d_.w_u : 0.0;
      double Hm[7][7] = {};
      for (int a = 0; a < 4; ++a) {
        for (int b = a; b < 4; ++b) Hm[a][b] = h * q.hess(a, b);
        Hm[a][6] = q.g[a];
      }
      Hm[4][4] = 2.0 * h * c * d_.w_omega;
      Hm[4][6] = w[P][5] + 2.0 * c * d_.w_omega * omega;
      Hm[5][5] = 2.0 * wu * h;
      Hm[5][6] = w[P][6] + 2.0 * wu * u;
      for (int a = 0; a < 4; ++a)  // the structure's order (buildStructure)
        for (int b = a; b < 4; ++b) values[q_++] = Hm[a][b];
      for (int a = 0; a < 4; ++a) values[q_++] = Hm[a][6];
      values[q_++] = Hm[4][4];
      values[q_++] = Hm[4][6];
      if (P == 1) values[q_++] = Hm[5][5];
      values[q_++] = Hm[5][6];
    }
  }
  for (int p = 0; p <= 2 * N_; ++p) {
    if (corners_at_[p].empty()) continue;
    const int o = pointOffset(p);
    J3 sum(0.0);
    const J3 th = J3::variable(x[o + 2], 0), b3 = J3::variable(x[o + 3], 1), b2 = J3::variable(x[o + 4], 2);
    BodyFrames<J3> f = bodyFrames<J3>(d_.vehicle, J3(x[o]), J3(x[o + 1]), th, b3, b2);
    for (int r : corners_at_[p]) {
      const double lam = y[corner_row0_ + r];
      if (lam == 0.0) continue;
      sum = sum + lam * cornerCoordinate<J3>(d_.vehicle, d_.corners[r], f);
    }
    for (int a = 0; a < 3; ++a)
      for (int b = a; b < 3; ++b) values[q_++] = sum.hess(a, b);
  }
}

}  // namespace g2t::refine::detail
