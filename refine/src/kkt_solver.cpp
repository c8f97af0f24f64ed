#include "kkt_solver.hpp"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace g2t::refine::detail {

KktSolver::KktSolver() : common_(new cholmod_common) {
  cholmod_start(common_);
  common_->print = 0;
  common_->error_handler = nullptr;
}

KktSolver::~KktSolver() {
  cholmod_finish(common_);
  delete common_;
}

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
  // 1. The fill-reducing order (CHOLMOD's AMD) of the given pattern.
  {
    std::vector<int> p = col_ptr, i = row_idx;
    cholmod_sparse a;
    std::memset(&a, 0, sizeof a);
    a.nrow = a.ncol = static_cast<size_t>(n_);
    a.nzmax = i.size();
    a.p = p.data();
    a.i = i.data();
    a.stype = 1;  // upper triangle stored
    a.itype = CHOLMOD_INT;
    a.xtype = CHOLMOD_PATTERN;
    a.dtype = CHOLMOD_DOUBLE;
    a.sorted = 1;
    a.packed = 1;
    perm_.resize(n_);
    if (!cholmod_amd(&a, nullptr, 0, perm_.data(), common_) || common_->status < CHOLMOD_OK)
      throw std::runtime_error("refine: CHOLMOD could not order the KKT pattern");
  }
  // 2. The pattern permuted once: entry (r, c) of the upper triangle goes to (pinv r, pinv c), stored in
  //    the upper triangle again (counting sort by column, then rows sorted within each column).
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
  analyse();
}

void KktSolver::analyse() {
  // Elimination tree (Liu's algorithm with path compression) of the permuted pattern.
  std::vector<int> parent(n_, -1), ancestor(n_, -1);
  for (int k = 0; k < n_; ++k) {
    for (int e = col_ptr_[k]; e < col_ptr_[k + 1]; ++e) {
      for (int i = row_idx_[e]; i != -1 && i < k;) {
        const int up = ancestor[i];
        ancestor[i] = k;
        if (up == -1) parent[i] = k;
        i = up;
      }
    }
  }
  // Row k of L: the columns reached from the entries of A(:, k) walking up the tree towards k.
  std::vector<int> flag(n_, -1), count(n_, 0);
  r_ptr_.assign(1, 0);
  r_col_.clear();
  for (int k = 0; k < n_; ++k) {
    flag[k] = k;
    const std::size_t start = r_col_.size();
    for (int e = col_ptr_[k]; e < col_ptr_[k + 1]; ++e) {
      for (int i = row_idx_[e]; flag[i] != k; i = parent[i]) {
        flag[i] = k;
        r_col_.push_back(i);
        ++count[i];
      }
    }
    std::sort(r_col_.begin() + static_cast<std::ptrdiff_t>(start), r_col_.end());
    r_ptr_.push_back(static_cast<int>(r_col_.size()));
  }
  // Columns of L: rows ascending, so that the entries above row k of column j come before L(k, j).
  l_ptr_.assign(n_ + 1, 0);
  for (int j = 0; j < n_; ++j) l_ptr_[j + 1] = l_ptr_[j] + count[j];
  std::vector<int> fill(l_ptr_.begin(), l_ptr_.end() - 1);
  l_row_.resize(r_col_.size());
  r_pos_.resize(r_col_.size());
  for (int k = 0; k < n_; ++k) {
    for (int t = r_ptr_[k]; t < r_ptr_[k + 1]; ++t) {
      const int p = fill[r_col_[t]]++;
      l_row_[p] = k;
      r_pos_[t] = p;
    }
  }
  l_val_.assign(l_row_.size(), 0.0);
  d_inv_.assign(n_, 0.0);
  work_ = Eigen::VectorXd::Zero(n_);
}

bool KktSolver::factor(const std::vector<double>& values, int* negative) {
  if (values.size() != target_.size())
    throw std::invalid_argument("refine: KKT factorisation: " + std::to_string(values.size()) + " values for a pattern of " +
                                std::to_string(target_.size()) + " entries");
  for (std::size_t k = 0; k < values.size(); ++k) values_[target_[k]] = values[k];
  // Up-looking LDL^T: row k solves L(0:k, 0:k) D l_k = A(0:k, k) along its stored pattern.
  double* x = work_.data();
  const int* li = l_row_.data();
  double* lx = l_val_.data();
  int neg = 0;
  for (int k = 0; k < n_; ++k) {
    for (int e = col_ptr_[k]; e < col_ptr_[k + 1]; ++e) x[row_idx_[e]] = values_[e];
    double d = x[k];
    x[k] = 0.0;
    for (int t = r_ptr_[k]; t < r_ptr_[k + 1]; ++t) {
      const int j = r_col_[t], pk = r_pos_[t];
      const double yj = x[j];
      x[j] = 0.0;
      for (int p = l_ptr_[j]; p < pk; ++p) x[li[p]] -= lx[p] * yj;
      const double l = yj * d_inv_[j];
      lx[pk] = l;
      d -= l * yj;
    }
    if (!(d != 0.0) || !std::isfinite(d)) {
      for (int t = r_ptr_[k]; t < r_ptr_[k + 1]; ++t) x[r_col_[t]] = 0.0;
      return false;
    }
    d_inv_[k] = 1.0 / d;
    if (d < 0.0) ++neg;
  }
  *negative = neg;
  return true;
}

void KktSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  if (b.size() != n_)
    throw std::invalid_argument("refine: KKT solve: right-hand side of size " + std::to_string(b.size()) +
                                ", matrix of size " + std::to_string(n_));
  double* y = work_.data();
  for (int k = 0; k < n_; ++k) y[k] = b[perm_[k]];
  for (int j = 0; j < n_; ++j) {  // L y = P b
    const double yj = y[j];
    for (int p = l_ptr_[j]; p < l_ptr_[j + 1]; ++p) y[l_row_[p]] -= l_val_[p] * yj;
  }
  for (int j = 0; j < n_; ++j) y[j] *= d_inv_[j];
  for (int j = n_ - 1; j >= 0; --j) {  // L^T z = D^-1 y
    double s = y[j];
    for (int p = l_ptr_[j]; p < l_ptr_[j + 1]; ++p) s -= l_val_[p] * y[l_row_[p]];
    y[j] = s;
  }
  x.resize(n_);
  for (int k = 0; k < n_; ++k) x[perm_[k]] = y[k];
  work_.setZero();
}

}  // namespace g2t::refine::detail
