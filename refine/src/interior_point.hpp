#pragma once
/// @file interior_point.hpp
/// A compact primal-dual interior-point method (after Waechter & Biegler's Ipopt, simplified) for
///   min f(x)  s.t.  c(x) = 0,  xl <= x <= xu   (inequalities enter through bounded slack variables).
/// Exact Lagrangian Hessian from the problem; each Newton step solves the sparse quasi-definite KKT
/// system [W + Sigma + dw I, J^T; J, -dc I] by LDL^T on an AMD order (kkt_solver.hpp), whose inertia drives the
/// Hessian regularisation dw. Globalised by an l1 merit function with a non-monotone backtracking line
/// search; monotone (Fiacco-McCormick) barrier decrease. The solver object is a workspace: it keeps the
/// analysed KKT pattern between solves of problems with the same structure, and the regularisation the
/// last solves' first iterations needed (a starting guess: it changes the number of factorisations, not
/// the result). Not thread-safe; one per thread.

#include <Eigen/Core>
#include <chrono>
#include <string>
#include <vector>

#include "kkt_solver.hpp"

namespace g2t::refine::detail {

/// Sparsity and bounds of a problem. Jacobian entries (jac_row, jac_col); Hessian entries of the upper
/// triangle (hess_row <= hess_col). Entries may repeat (their values are summed). Infinite bounds: +-inf.
struct NlpStructure {
  int n = 0, m = 0;
  std::vector<int> jac_row, jac_col, hess_row, hess_col;
  Eigen::VectorXd xl, xu;
};

class NlpProblem {
 public:
  virtual ~NlpProblem() = default;
  virtual const NlpStructure& structure() const = 0;
  /// f(x); its gradient when `grad` is not null.
  virtual double objective(const Eigen::VectorXd& x, Eigen::VectorXd* grad) = 0;
  /// c(x); the Jacobian's values (structure order) when `jac` is not null.
  virtual void constraints(const Eigen::VectorXd& x, Eigen::VectorXd& c, std::vector<double>* jac) = 0;
  /// Values (structure order) of the upper triangle of the Hessian of f + y^T c.
  virtual void hessian(const Eigen::VectorXd& x, const Eigen::VectorXd& y, std::vector<double>& values) = 0;
};

struct IpmOptions {
  int max_iterations = 150;
  // The refined path is re-simulated, shot onto the goal and checked afterwards (refiner.cpp), so the
  // solver needs a nearly optimal, nearly feasible point, not 1e-9: primal 1e-6 and a barrier floor of
  // tol_compl / 10 = 1e-4 save ~20 % of the iterations against 1e-9 / 1e-6 at the same refined cost
  // (measured figures: bench/README.md).
  double tol_primal = 1e-6;    ///< ||c||_inf at convergence
  double tol_dual = 1e-4;      ///< scaled ||grad L||_inf at convergence
  double tol_compl = 1e-3;     ///< complementarity at convergence; the barrier's floor is a tenth of it
  double mu_init = 3e-2;       ///< initial barrier of a solve without a dual warm start
  /// Barrier decrease factor in (0, 1): mu <- max(tol_compl / 10, mu_decrease * mu) once the barrier
  /// problem's error is at most 10 mu. Linear rather than Ipopt's min(0.2 mu, mu^1.5): smaller jumps of
  /// the central path, which threw nearly feasible iterates back (refine/README.md, "Solver").
  double mu_decrease = 0.2;
  double bound_push = 1e-3;    ///< initial point pushed this far (relative) inside its bounds
  /// Initial bound multipliers z = min(mu_init / slack, this): a warm start puts many variables within
  /// bound_push of a bound that is not active at the solution (clamped u, steering), and mu / slack would
  /// give them multipliers up to 10 that take several short dual steps to release.
  double bound_mult_init_max = 1.0;
  int max_rescues = 5;         ///< line-search failures answered by a short step and a filter reset
  double acceptable_dual = 1e-2;   ///< acceptable level: scaled ||grad L||_inf
  double acceptable_compl = 1e-3;  ///< acceptable level: complementarity
  int acceptable_iterations = 3;   ///< consecutive iterations at the acceptable level that end the solve
  /// Stall detector: the solve ends (kStalled) when the smallest ||c||_inf so far has not halved within
  /// this many iterations while it is above stall_primal. A warm start that converges is feasible to
  /// ~1e-6 within ~20 iterations; one that creeps (tiny steps cut by the bounds, a large Hessian
  /// regularisation) used to run to the iteration limit, and the refiner's next attempt or lattice
  /// candidate then starts that much later. 0 disables it.
  int stall_iterations = 25;
  double stall_primal = 1e-4;
  /// The solve stops (kTimeLimit) at the first iteration that begins after this moment (steady clock).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  bool trace = false;              ///< one line per iteration on stderr (development)
};

enum class IpmStatus { kConverged, kAcceptable, kIterationLimit, kStalled, kLineSearchFailed, kFactorisationFailed, kNotFinite, kTimeLimit };
const char* toString(IpmStatus s);

struct IpmResult {
  IpmStatus status = IpmStatus::kIterationLimit;
  int iterations = 0;
  double objective = 0.0;
  double primal_inf = 0.0;  ///< ||c||_inf at the returned point
  double dual_inf = 0.0;    ///< ||grad L||_inf at the returned point (unscaled)
  double mu = 0.0;          ///< barrier parameter at the end
  Eigen::VectorXd x, y;
  Eigen::VectorXd zl, zu;   ///< bound multipliers at the returned point (0 for infinite bounds)
};

/// Dual warm start for a re-solve of a problem that extends a solved one (same leading variables and
/// constraints, rows or variables appended): y's leading entries, the leading variables' bound
/// multipliers (used where positive and the bound is finite) and the initial barrier. Entries beyond
/// the given vectors start as in a cold start.
struct IpmWarmStart {
  Eigen::VectorXd y, zl, zu;
  double mu = 1e-2;
};

class InteriorPoint {
 public:
  /// Solves from x0 (pushed inside its bounds). Re-analyses the KKT pattern when the problem's
  /// structure differs from the last one solved. Throws std::invalid_argument when mu_init <= 0 or
  /// mu_decrease is not in (0, 1).
  IpmResult solve(NlpProblem& problem, const Eigen::VectorXd& x0, const IpmOptions& options = {},
                  const IpmWarmStart* warm = nullptr);

 private:
  void buildPattern(const NlpStructure& s);
  void solveRefined(const Eigen::VectorXd& rhs, Eigen::VectorXd& sol);
  void assemble(const NlpStructure& s, const std::vector<double>& hess, const std::vector<double>& jac,
                const Eigen::VectorXd& sigma, double dw, double dc);
  /// Rewrites the assembled matrix's diagonal for another dw (the Hessian and Jacobian values stay).
  void setDiagonal(const NlpStructure& s, const Eigen::VectorXd& sigma, double dw, double dc);

  KktSolver kkt_;
  // Where each source entry lands in the KKT solver's (permuted) value store.
  std::vector<int> hess_pos_, jac_pos_, diag_pos_;
  std::vector<int> hess_first_, hess_more_, jac_first_, jac_more_;  ///< entries writing / adding to their slot
  std::vector<int> unwritten_;     ///< slots no Hessian or Jacobian entry writes (zero before the diagonal)
  std::vector<double> diag_base_;  ///< the assembled diagonal before sigma + dw and -dc are added
  Eigen::VectorXd refine_r_, refine_d_;  ///< iterative refinement's residual and correction (kept allocated)
  std::vector<int> key_jac_row_, key_jac_col_, key_hess_row_, key_hess_col_;
  int key_n_ = -1, key_m_ = -1;
  int first_rung_[2] = {0, 0};  ///< inertia ladder rung the first iteration of the last cold / warm solve needed
  int solves_ = 0;  ///< KKT solves (iterative refinement included) in the current solve, for the trace
};

}  // namespace g2t::refine::detail
