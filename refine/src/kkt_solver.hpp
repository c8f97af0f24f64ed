#pragma once
/// @file kkt_solver.hpp
/// Sparse symmetric (quasi-definite) KKT factorisation LDL^T without pivoting, by SuiteSparse: the pattern
/// is analysed once (AMD's fill-reducing order with its dense nodes each moved to right after its last
/// neighbour, the pattern permuted into it, LDL's symbolic analysis:
/// elimination tree and column counts of L); a factorisation only scatters the values and runs LDL's
/// numeric factorisation, and reports the inertia (the number of negative pivots of D, which by
/// Sylvester's law equals the number of negative eigenvalues). No global state: one solver per thread.

#include <Eigen/Core>
#include <vector>

namespace g2t::refine::detail {

class KktSolver {
 public:
  KktSolver() = default;
  KktSolver(const KktSolver&) = delete;
  KktSolver& operator=(const KktSolver&) = delete;

  /// Sets the pattern (upper triangle, compressed columns, sorted rows) of
  /// an n x n matrix and analyses it. The arrays are copied. Throws std::invalid_argument on a malformed
  /// pattern, std::runtime_error when AMD cannot order it.
  void setPattern(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx);
  /// Factorises the matrix with these values (same order as row_idx). Returns false on a zero or
  /// non-finite pivot; else `negative` = number of negative pivots. Throws std::invalid_argument when
  /// the number of values is not the pattern's.
  bool factor(const std::vector<double>& values, int* negative);
  /// The matrix's values in the solver's own (permuted) store, for assembling in place: entry k of the
  /// given pattern is values()[slot(k)]. factor(negative) factorises what is stored there.
  std::vector<double>& values() { return values_; }
  int slot(int k) const { return target_[k]; }
  bool factor(int* negative);
  /// r = b - K x with the stored values (for iterative refinement). Throws std::invalid_argument on sizes
  /// other than n.
  void residual(const Eigen::VectorXd& b, const Eigen::VectorXd& x, Eigen::VectorXd& r);
  /// Keeps the current factorisation aside: the next factor() works in a second store, and restore()
  /// makes the kept one current again (a failed trial then costs no re-factorisation). L's pattern is
  /// the same for every factorisation; only L's values and D are stored twice.
  void stash();
  /// Makes the factorisation kept by the last stash() current (for solve()). Throws std::logic_error when
  /// nothing is stashed.
  void restore();
  /// Solves with the current factorisation, which must have succeeded: x = K^-1 b (x may be b). Throws
  /// std::invalid_argument when b's size is not n.
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);

 private:
  void order(const std::vector<int>& col_ptr, const std::vector<int>& row_idx);
  void placeDenseAfterNeighbours(const std::vector<int>& col_ptr, const std::vector<int>& row_idx);
  void permutePattern(const std::vector<int>& col_ptr, const std::vector<int>& row_idx);

  int n_ = 0;
  std::vector<int> perm_;              ///< fill-reducing order: row k of the permuted matrix is row perm_[k]
  std::vector<int> col_ptr_, row_idx_;  ///< permuted pattern (upper triangle)
  std::vector<int> target_;            ///< where each given entry lands in the permuted pattern
  std::vector<double> values_;
  // LDL's arrays for the permuted matrix: symbolic (Lp, Parent, Lnz), L and D, workspace (Y, Pattern, Flag).
  std::vector<int> l_ptr_, parent_, l_nz_, l_row_, pattern_, flag_;
  std::vector<double> l_val_[2], d_[2], y_;
  int active_ = 0;    ///< store of the current factorisation
  int stashed_ = -1;  ///< store kept by stash(), -1: none
  std::vector<double> work_, work2_;  ///< permuted vectors of solve() and residual()
};

}  // namespace g2t::refine::detail
