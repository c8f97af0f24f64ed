#include "kkt_solver.hpp"

#include <amd.h>
extern "C" {  // ldl.h (SuiteSparse 5) declares C functions without a C++ guard
#include <ldl.h>
}

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace g2t::refine::detail {

void KktSolver::setPattern(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx) {
  if (n < 0 || col_ptr.size() != static_cast<std::size_t>(n) + 1 || col_ptr[0] != 0 ||
      col_ptr[n] != static_cast<int>(row_idx.size()))
    throw std::invalid_argument("refine: KKT pattern: column pointers do not match n = " + std::to_string(n));
  for (int c = 0; c < n; ++c) {
    for (int k = col_ptr[c]; k < col_ptr[c + 1]; ++k) {
      if (row_idx[k] < 0 || row_idx[k] > c || (k > col_ptr[c] && row_idx[k] <= row_idx[k - 1]))
        throw std::invalid_argument("refine: KKT pattern: column " + std::to_string(c) +
                                    " has a row index outside the upper triangle or unsorted");
    }
  }
  n_ = n;
  order(col_ptr, row_idx);
  permutePattern(col_ptr, row_idx);
  // LDL's symbolic analysis of the permuted pattern (no permutation passed: it is applied already).
  l_ptr_.assign(n_ + 1, 0);
  parent_.assign(n_, -1);
  l_nz_.assign(n_, 0);
  flag_.assign(n_, 0);
  ldl_symbolic(n_, col_ptr_.data(), row_idx_.data(), l_ptr_.data(), parent_.data(), l_nz_.data(), flag_.data(),
               nullptr, nullptr);
  l_row_.assign(l_ptr_[n_], 0);
  for (int k = 0; k < 2; ++k) {
    l_val_[k].assign(l_ptr_[n_], 0.0);
    d_[k].assign(n_, 0.0);
  }
  active_ = 0;
  stashed_ = -1;
  y_.assign(n_, 0.0);
  work_.assign(n_, 0.0);
  work2_.assign(n_, 0.0);
  pattern_.assign(n_, 0);
}

void KktSolver::order(const std::vector<int>& col_ptr, const std::vector<int>& row_idx) {
  perm_.resize(n_);
  if (n_ == 0) return;
  // AMD orders the pattern of A + A^T; the upper triangle (sorted, no duplicates) describes it. Its
  // default dense-row treatment stays (AMD_DENSE < 0 took AMD 3-11x longer, parking lot 1.1 -> 12.6 ms,
  // more than its better placement of the dense rows saved); the placement is done below instead.
  double info[AMD_INFO];
  const int status = amd_order(n_, col_ptr.data(), row_idx.data(), perm_.data(), nullptr, info);
  if (status != AMD_OK)
    throw std::runtime_error("refine: AMD could not order the KKT pattern (n = " + std::to_string(n_) +
                             ", status " + std::to_string(status) + ")");
  if (info[AMD_NDENSE] > 0) placeDenseAfterNeighbours(col_ptr, row_idx);
}

void KktSolver::placeDenseAfterNeighbours(const std::vector<int>& col_ptr, const std::vector<int>& row_idx) {
  // AMD orders dense nodes (more than max(16, 10 sqrt(n)) neighbours in A + A^T) last. A dense node
  // eliminated right after the last of its other neighbours leaves the columns after that out of its
  // row of L: a step length h_j then adds fill within its own segment only (sum of squared column
  // counts of L, reverse parking 454 k -> 428 k, open area 413 k -> 383 k; one dense node: unchanged).
  std::vector<int> degree(n_, 0);
  for (int c = 0; c < n_; ++c)
    for (int k = col_ptr[c]; k < col_ptr[c + 1]; ++k)
      if (row_idx[k] != c) ++degree[c], ++degree[row_idx[k]];
  const double dense = std::max(16.0, 10.0 * std::sqrt(static_cast<double>(n_)));
  std::vector<int> pos(n_);
  for (int k = 0; k < n_; ++k) pos[perm_[k]] = k;
  std::vector<int> last(n_, -1);  // per dense node: the position of its last non-dense neighbour
  for (int c = 0; c < n_; ++c) {
    for (int k = col_ptr[c]; k < col_ptr[c + 1]; ++k) {
      const int r = row_idx[k];
      if (r == c || (degree[r] > dense) == (degree[c] > dense)) continue;
      const int d = degree[r] > dense ? r : c;
      last[d] = std::max(last[d], pos[r + c - d]);
    }
  }
  std::vector<std::vector<int>> after(n_ + 1);  // dense nodes to place after position k - 1
  std::vector<int> placed;
  placed.reserve(n_);
  for (int k = 0; k < n_; ++k)
    if (degree[perm_[k]] > dense) after[last[perm_[k]] + 1].push_back(perm_[k]);
  for (int k = 0; k <= n_; ++k) {
    placed.insert(placed.end(), after[k].begin(), after[k].end());
    if (k < n_ && degree[perm_[k]] <= dense) placed.push_back(perm_[k]);
  }
  perm_ = std::move(placed);
}

void KktSolver::permutePattern(const std::vector<int>& col_ptr, const std::vector<int>& row_idx) {
  // Entry (r, c) of the upper triangle goes to (pinv r, pinv c), stored in the upper triangle again
  // (counting sort by column, then rows sorted within each column).
  std::vector<int> pinv(n_);
  for (int k = 0; k < n_; ++k) pinv[perm_[k]] = k;
  col_ptr_.assign(n_ + 1, 0);
  for (int c = 0; c < n_; ++c)
    for (int k = col_ptr[c]; k < col_ptr[c + 1]; ++k) ++col_ptr_[std::max(pinv[row_idx[k]], pinv[c]) + 1];
  for (int c = 0; c < n_; ++c) col_ptr_[c + 1] += col_ptr_[c];
  std::vector<std::pair<int, int>> entries(row_idx.size());  // (permuted row, source entry) by column
  std::vector<int> next(col_ptr_.begin(), col_ptr_.end() - 1);
  for (int c = 0; c < n_; ++c) {
    for (int k = col_ptr[c]; k < col_ptr[c + 1]; ++k) {
      const int a = pinv[row_idx[k]], b = pinv[c];
      entries[next[std::max(a, b)]++] = {std::min(a, b), k};
    }
  }
  row_idx_.resize(row_idx.size());
  target_.resize(row_idx.size());
  for (int c = 0; c < n_; ++c) {
    std::sort(entries.begin() + col_ptr_[c], entries.begin() + col_ptr_[c + 1]);
    for (int e = col_ptr_[c]; e < col_ptr_[c + 1]; ++e) {
      row_idx_[e] = entries[e].first;
      target_[entries[e].second] = e;
    }
  }
  values_.assign(row_idx_.size(), 0.0);
}

bool KktSolver::factor(const std::vector<double>& values, int* negative) {
  if (values.size() != target_.size())
    throw std::invalid_argument("refine: KKT factorisation: " + std::to_string(values.size()) + " values for a pattern of " +
                                std::to_string(target_.size()) + " entries");
  for (std::size_t k = 0; k < values.size(); ++k) values_[target_[k]] = values[k];
  return factor(negative);
}

bool KktSolver::factor(int* negative) {
  // ldl_numeric returns the first column with a zero pivot (n when there is none).
  const int done = ldl_numeric(n_, col_ptr_.data(), row_idx_.data(), values_.data(), l_ptr_.data(), parent_.data(),
                               l_nz_.data(), l_row_.data(), l_val_[active_].data(), d_[active_].data(), y_.data(),
                               pattern_.data(), flag_.data(), nullptr, nullptr);
  if (done < n_) return false;
  int neg = 0;
  for (const double d : d_[active_]) {
    if (!std::isfinite(d)) return false;
    if (d < 0.0) ++neg;
  }
  *negative = neg;
  return true;
}

void KktSolver::residual(const Eigen::VectorXd& b, const Eigen::VectorXd& x, Eigen::VectorXd& r) {
  if (b.size() != n_ || x.size() != n_)
    throw std::invalid_argument("refine: KKT residual: vectors of size " + std::to_string(b.size()) + " and " +
                                std::to_string(x.size()) + ", matrix of size " + std::to_string(n_));
  // In the permuted order (contiguous access to the stored upper triangle; through the slots in the
  // given order it took ~10 % longer per solve): column c's products with x[c] go to the rows above,
  // its rows' products with x are summed in a register for row c, and the diagonal, the column's last
  // entry when present, counted by both halves, is taken out once.
  double* rp = work_.data();
  double* xp = work2_.data();
  for (int k = 0; k < n_; ++k) rp[k] = b[perm_[k]], xp[k] = x[perm_[k]];
  const double* v = values_.data();
  const int* ri = row_idx_.data();
  for (int c = 0, k = 0; c < n_; ++c) {
    const double sc = xp[c];
    const int end = col_ptr_[c + 1];
    const double diag = end > col_ptr_[c] && ri[end - 1] == c ? v[end - 1] : 0.0;
    double acc = 0.0;
    for (; k < end; ++k) {
      rp[ri[k]] -= v[k] * sc;
      acc += v[k] * xp[ri[k]];
    }
    rp[c] -= acc - diag * sc;
  }
  r.resize(n_);
  for (int k = 0; k < n_; ++k) r[perm_[k]] = rp[k];
}

void KktSolver::stash() {
  stashed_ = active_;
  active_ = 1 - active_;
}

void KktSolver::restore() {
  if (stashed_ < 0) throw std::logic_error("refine: KKT solver: restore() without a stashed factorisation");
  active_ = stashed_;
  stashed_ = -1;
}

void KktSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (b.size() != n_)
    throw std::invalid_argument("refine: KKT solve: right-hand side of size " + std::to_string(b.size()) +
                                ", matrix of size " + std::to_string(n_));
  double* y = work_.data();
  // y = P b (ldl_perm only reads b; its C interface is not const-qualified).
  ldl_perm(n_, y, const_cast<double*>(b.data()), perm_.data());
  const double* lx = l_val_[active_].data();
  // (LDL's C interface is not const-qualified; it only reads L and D here.)
  ldl_lsolve(n_, y, l_ptr_.data(), l_row_.data(), const_cast<double*>(lx));
  ldl_dsolve(n_, y, d_[active_].data());
  ldl_ltsolve(n_, y, l_ptr_.data(), l_row_.data(), const_cast<double*>(lx));
  x.resize(n_);
  ldl_permt(n_, x.data(), y, perm_.data());
}

}  // namespace g2t::refine::detail
