#pragma once
/// @file kkt_solver.hpp
/// Sparse symmetric (quasi-definite) KKT factorisation LDL^T without pivoting, on a pattern analysed
/// once: CHOLMOD's AMD order, then the elimination tree and the pattern of every row of L
/// in that order. A factorisation only scatters the values and runs the numeric up-looking LDL^T along
/// the stored row patterns (no per-call symbolic work); it reports the inertia (the number of negative
/// pivots of D, which by Sylvester's law equals the number of negative eigenvalues).
/// One instance owns one cholmod_common (used by the analysis only): no global state, one solver per thread.

#include <Eigen/Core>
#include <vector>

struct cholmod_common_struct;

namespace g2t::refine::detail {

class KktSolver {
 public:
  KktSolver();
  ~KktSolver();
  KktSolver(const KktSolver&) = delete;
  KktSolver& operator=(const KktSolver&) = delete;

  /// Sets the pattern (upper triangle, compressed columns, sorted rows) of
  /// an n x n matrix and analyses it. The arrays are copied. Throws std::invalid_argument on a malformed
  /// pattern, std::runtime_error when CHOLMOD cannot order it.
  void setPattern(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx);
  /// Factorises the matrix with these values (same order as row_idx). Returns false on a zero or
  /// non-finite pivot; else `negative` = number of negative pivots. Throws std::invalid_argument when
  /// the number of values is not the pattern's.
  bool factor(const std::vector<double>& values, int* negative);
  /// Solves with the last factorisation, which must have succeeded: x = K^-1 b. Throws
  /// std::invalid_argument when b's size is not n.
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);

 private:
  void analyse();

  cholmod_common_struct* common_ = nullptr;
  int n_ = 0;
  std::vector<int> perm_;              ///< fill-reducing order: row k of the permuted matrix is row perm_[k]
  std::vector<int> col_ptr_, row_idx_;  ///< permuted pattern (upper triangle)
  std::vector<int> target_;            ///< where each given entry lands in the permuted pattern
  std::vector<double> values_;
  // L (unit lower, by columns, rows ascending) and D^-1 of the permuted matrix.
  std::vector<int> l_ptr_, l_row_;
  std::vector<double> l_val_, d_inv_;
  // Pattern of row k of L (columns ascending) and where each of its entries sits in l_row_ / l_val_.
  std::vector<int> r_ptr_, r_col_, r_pos_;
  Eigen::VectorXd work_;
};

}  // namespace g2t::refine::detail
