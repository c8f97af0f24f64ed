#pragma once
/// @file transcription.hpp
/// The refinement OCP transcribed by Hermite-Simpson collocation (separated form) into an NLP for the
/// interior-point solver. Theory: refine/README.md.
///
/// Variables, interval k of N: node state x_k (7: x3, y3, theta3, beta3, beta2, alpha, omega), midpoint
/// state m_k (7), control u_k (steering acceleration, constant over the interval); the last node x_N;
/// one step length h_j (m of truck travel) per segment of constant driving direction v_j; one slack per
/// corridor row. Constraints: x_0 = start; per interval x_{k+1} - x_k - h/6 (F_k + 4 F_m + F_{k+1}) = 0
/// and m_k - (x_k + x_{k+1})/2 - h/8 (F_k - F_{k+1}) = 0 with F = stateRate(., u_k, v_j); x_N = goal;
/// omega = 0 at every switch of direction; corridor rows: a body corner's coordinate in its safe box's
/// frame minus its slack = 0, the slack bounded by the box. Objective: sum over intervals of
/// h/6 (phi_k + 4 phi_m + phi_{k+1}) with phi = factor_j * trailer speed + w_omega omega^2, plus
/// w_u h u_k^2. Exact gradients, Jacobians and Lagrangian Hessian (jet.hpp, Eigen AutoDiff). The
/// Jacobian and Hessian structures hold only the model's structural non-zeros (which state rate depends
/// on which state, which body on which pose component: probed by forward AD at generic points), so
/// that the KKT matrix carries no explicit zeros into the factorisation. The evaluations share per-point
/// caches (keyed by x): one Transcription per thread.

#include <array>
#include <vector>

#include "g2t/model/vehicle.hpp"
#include "interior_point.hpp"
#include "jet.hpp"

namespace g2t::refine::detail {

struct Segment {
  int intervals = 0;      ///< N_j
  double v = 1.0;         ///< +1 forward, -1 backward
  double factor = 1.0;    ///< cost per metre of trailer path
  double h_lo = 0.0, h_hi = 0.0;  ///< bounds of the step length, m of truck travel
};

/// One corridor row: the coordinate `axis` (0: along heading psi, 1: left of it) of corner `corner`
/// (0 rear-right, 1 front-right, 2 front-left, 3 rear-left) of body `body` (0 trailer, 1 dolly, 2 truck)
/// at point `point` (2k: node k, 2k + 1: midpoint of interval k), measured in the box frame with origin
/// (ox, oy) and heading psi, must lie in [lo, hi].
struct CornerRow {
  int point = 0, body = 0, corner = 0, axis = 0;
  double ox = 0.0, oy = 0.0, psi = 0.0, lo = 0.0, hi = 0.0;
};

struct OcpData {
  model::VehicleParams vehicle;
  std::vector<Segment> segments;
  std::array<double, 7> start{}, goal{};
  std::vector<double> alpha_bound;  ///< per point (2N + 1 entries, index as CornerRow::point)
  double w_omega = 1.0, w_u = 0.1;
  double beta3_bound = 1.5, beta2_bound = 1.5;  ///< |beta3|, |beta2| at the points, rad
  std::vector<CornerRow> corners;
  /// Trust region: |x3 - x3_ref|, |y3 - y3_ref| <= trust_m[p] at every free point p (reference per
  /// point, 2 entries each, and half-width per point, m; both empty = none).
  std::vector<double> xy_ref;
  std::vector<double> trust_m;
};

class Transcription : public NlpProblem {
 public:
  explicit Transcription(OcpData data);

  const NlpStructure& structure() const override { return s_; }
  double objective(const Eigen::VectorXd& x, Eigen::VectorXd* grad) override;
  void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& c, std::vector<double>* jac) override;
  void hessian(const Eigen::VectorXd& x, const Eigen::VectorXd& y, std::vector<double>& values) override;

  const OcpData& data() const { return d_; }
  int intervals() const { return N_; }
  int segmentOf(int interval) const { return seg_of_[interval]; }
  /// Offset of point p's state (2k: node k, 2k + 1: midpoint k).
  static int pointOffset(int p) { return p % 2 == 0 ? 15 * (p / 2) : 15 * (p / 2) + 7; }
  static int uOffset(int k) { return 15 * k + 14; }
  int hOffset(int j) const { return 15 * N_ + 7 + j; }
  int slackOffset(int r) const { return 15 * N_ + 7 + static_cast<int>(d_.segments.size()) + r; }
  /// The planner's cost of x: sum of factor_j times the trailer path length (Simpson), m.
  double plannerCost(const Eigen::VectorXd& x) const;
  /// Sets every corridor slack of x to its row's corner coordinate at x's states.
  void fillSlacks(Eigen::VectorXd& x) const;
  /// Number of variables before the slacks (states, controls, steps).
  int coreVariables() const { return 15 * N_ + 7 + static_cast<int>(d_.segments.size()); }
  /// Number of constraints before the corridor rows (start, defects, goal, switches).
  int coreConstraints() const { return corner_row0_; }

 private:
  void probeSparsity();
  void buildStructure();
  OcpData d_;
  /// Structural non-zeros: rate_dep_[i][j] when F_i depends on state j, rate_dep_u_[i] when on u,
  /// corner_dep_[b][j] when a corner of body b depends on pose component j.
  std::array<std::array<bool, 7>, 7> rate_dep_{};
  std::array<bool, 7> rate_dep_u_{};
  std::array<std::array<bool, 5>, 3> corner_dep_{};
  /// Per state-rate row i: the node columns of its defect rows (i itself and the states F_i depends on)
  /// and the states F_i depends on; the Jacobian entries of one block of 7 defect rows.
  std::array<std::vector<int>, 7> node_cols_, rate_cols_;
  int jac_per_interval_ = 0;
  std::vector<int> corner_jac_pos_;  ///< first Jacobian entry of each corner row
  int N_ = 0;
  std::vector<int> seg_of_;
  std::vector<int> switch_nodes_;
  std::vector<std::vector<int>> corners_at_;  ///< corner rows per point
  /// Per collocation point (index as CornerRow::point), for v = +1 (F = v f exactly for v = +-1): the
  /// pose rate f and the signed trailer speed, with their first derivatives in (theta3, beta3, beta2,
  /// alpha) when `grads_x_` holds the states (Eigen AutoDiff: the same values bit for bit as per
  /// interval before), and as second-order jets at the states of `jets_x_` (the Hessian's). Each is
  /// evaluated once per x and shared by objective(), constraints() and hessian() (a node by both its
  /// intervals).
  struct PointValues {
    std::array<double, 5> f{};
    double speed = 0.0;
    std::array<std::array<double, 4>, 5> df{};
    std::array<double, 4> dspeed{};
  };
  struct PointJets {
    std::array<Jet<4>, 5> f;
    Jet<4> speed{0.0};
  };
  const std::vector<PointValues>& valuesAt(const Eigen::VectorXd& x, bool derivatives);
  const std::vector<PointJets>& jetsAt(const Eigen::VectorXd& x);
  std::vector<PointValues> values_;
  std::vector<PointJets> jets_;
  Eigen::VectorXd values_x_, grads_x_, jets_x_;  ///< the states the caches hold (empty: none)
  /// Writes interval k's 14 defect rows of the Jacobian (structure order) to out.
  void putIntervalJacobian(int k, double v, double h, const double (*F)[7], const std::vector<PointValues>& pv,
                           double* out) const;
  int corner_row0_ = 0;
  NlpStructure s_;
};

}  // namespace g2t::refine::detail
