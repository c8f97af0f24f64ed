#pragma once
/// @file kkt_solver.hpp
/// Sparse symmetric (quasi-definite) KKT factorisation with CHOLMOD's simplicial LDL^T: the pattern is
/// analysed once (AMD ordering) and permuted once into that order, so that every factorisation only
/// scatters the values and refactorises (no per-call transposes); it reports the inertia (the number of
/// negative pivots of D, which by Sylvester's law equals the number of negative eigenvalues).
/// One instance owns one cholmod_common: no global state, one solver per thread.

#include <Eigen/Core>
#include <vector>

struct cholmod_common_struct;
struct cholmod_factor_struct;

namespace g2t::refine::detail {

class KktSolver {
 public:
  KktSolver();
  ~KktSolver();
  KktSolver(const KktSolver&) = delete;
  KktSolver& operator=(const KktSolver&) = delete;

  /// Sets the pattern (upper triangle, compressed columns, sorted rows) of an n x n matrix and analyses
  /// it. The arrays are copied.
  void setPattern(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx);
  /// Factorises the matrix with these values (same order as row_idx). Returns false on a zero pivot or
  /// a CHOLMOD failure; else `negative` = number of negative pivots.
  bool factor(const std::vector<double>& values, int* negative);
  /// Solves with the last factorisation: x = K^-1 b.
  void solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);

 private:
  cholmod_common_struct* common_ = nullptr;
  cholmod_factor_struct* factor_ = nullptr;
  int n_ = 0;
  std::vector<int> perm_;              ///< fill-reducing order: row k of the permuted matrix is row perm_[k]
  std::vector<int> col_ptr_, row_idx_;  ///< permuted pattern (upper triangle)
  std::vector<int> target_;            ///< where each given entry lands in the permuted pattern
  std::vector<double> values_;
  Eigen::VectorXd b_;
};

}  // namespace g2t::refine::detail
