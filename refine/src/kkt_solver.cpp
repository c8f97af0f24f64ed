#include "kkt_solver.hpp"

#include <cholmod.h>

#include <cmath>
#include <algorithm>
#include <cstring>
#include <utility>
#include <stdexcept>

namespace g2t::refine::detail {

namespace {
cholmod_sparse view(int n, std::vector<int>& p, std::vector<int>& i, std::vector<double>& x) {
  cholmod_sparse a;
  std::memset(&a, 0, sizeof a);
  a.nrow = a.ncol = static_cast<size_t>(n);
  a.nzmax = x.size();
  a.p = p.data();
  a.i = i.data();
  a.x = x.data();
  a.stype = 1;  // upper triangle stored
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  return a;
}
}  // namespace

KktSolver::KktSolver() : common_(new cholmod_common) {
  cholmod_start(common_);
  common_->print = 0;
  common_->error_handler = nullptr;
  common_->supernodal = CHOLMOD_SIMPLICIAL;
  common_->final_ll = 0;  // keep LDL^T: D carries the inertia
  common_->nmethods = 1;
  common_->method[0].ordering = CHOLMOD_AMD;
  common_->postorder = 1;
  common_->quick_return_if_not_posdef = 0;
}

KktSolver::~KktSolver() {
  if (factor_) cholmod_free_factor(&factor_, common_);
  cholmod_finish(common_);
  delete common_;
}

void KktSolver::setPattern(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx) {
  if (factor_) cholmod_free_factor(&factor_, common_);
  n_ = n;
  // 1. The fill-reducing order (AMD, postordered) of the given pattern.
  {
    std::vector<int> p = col_ptr, i = row_idx;
    std::vector<double> x(row_idx.size(), 0.0);
    cholmod_sparse a = view(n_, p, i, x);
    common_->nmethods = 1;
    common_->method[0].ordering = CHOLMOD_AMD;
    common_->postorder = 1;
    cholmod_factor* f = cholmod_analyze(&a, common_);
    if (!f || common_->status < CHOLMOD_OK) throw std::runtime_error("refine: CHOLMOD could not analyse the KKT pattern");
    const int* perm = static_cast<const int*>(f->Perm);
    perm_.assign(perm, perm + n_);
    cholmod_free_factor(&f, common_);
  }
  // 2. The pattern permuted once: entry (r, c) of the upper triangle goes to (pinv r, pinv c), stored in
  //    the upper triangle again. Factorising it in the natural order spares CHOLMOD the two permuted
  //    transposes per factorisation that a permuted upper-triangular input needs.
  std::vector<int> pinv(n_);
  for (int k = 0; k < n_; ++k) pinv[perm_[k]] = k;
  std::vector<std::vector<std::pair<int, int>>> cols(n_);  // (row, source entry)
  for (int c = 0; c < n_; ++c) {
    for (int k = col_ptr[c]; k < col_ptr[c + 1]; ++k) {
      const int a = pinv[row_idx[k]], b = pinv[c];
      cols[std::max(a, b)].emplace_back(std::min(a, b), k);
    }
  }
  col_ptr_.assign(1, 0);
  row_idx_.clear();
  target_.assign(row_idx.size(), 0);
  for (auto& c : cols) {
    std::sort(c.begin(), c.end());
    for (const auto& [r, k] : c) {
      target_[k] = static_cast<int>(row_idx_.size());
      row_idx_.push_back(r);
    }
    col_ptr_.push_back(static_cast<int>(row_idx_.size()));
  }
  values_.assign(row_idx_.size(), 0.0);
  cholmod_sparse a = view(n_, col_ptr_, row_idx_, values_);
  common_->method[0].ordering = CHOLMOD_NATURAL;
  common_->postorder = 0;
  factor_ = cholmod_analyze(&a, common_);
  if (!factor_ || common_->status < CHOLMOD_OK) throw std::runtime_error("refine: CHOLMOD could not analyse the KKT pattern");
  b_.resize(n_);
}

bool KktSolver::factor(const std::vector<double>& values, int* negative) {
  for (std::size_t k = 0; k < values.size(); ++k) values_[target_[k]] = values[k];
  cholmod_sparse a = view(n_, col_ptr_, row_idx_, values_);
  const int ok = cholmod_factorize(&a, factor_, common_);
  if (!ok || common_->status != CHOLMOD_OK || factor_->minor < factor_->n) return false;
  // Simplicial LDL^T: D is the first entry of each column of L.
  const int* lp = static_cast<const int*>(factor_->p);
  const double* lx = static_cast<const double*>(factor_->x);
  int neg = 0;
  for (int j = 0; j < n_; ++j) {
    const double d = lx[lp[j]];
    if (!(d != 0.0) || !std::isfinite(d)) return false;
    if (d < 0.0) ++neg;
  }
  *negative = neg;
  return true;
}

void KktSolver::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) {
  cholmod_dense bd;
  std::memset(&bd, 0, sizeof bd);
  bd.nrow = bd.d = bd.nzmax = static_cast<size_t>(n_);
  bd.ncol = 1;
  for (int k = 0; k < n_; ++k) b_[k] = b[perm_[k]];
  bd.x = b_.data();
  bd.xtype = CHOLMOD_REAL;
  bd.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* xd = cholmod_solve(CHOLMOD_A, factor_, &bd, common_);
  if (!xd) throw std::runtime_error("refine: CHOLMOD solve failed");
  const double* xp = static_cast<const double*>(xd->x);
  x.resize(n_);
  for (int k = 0; k < n_; ++k) x[perm_[k]] = xp[k];
  cholmod_free_dense(&xd, common_);
}

}  // namespace g2t::refine::detail
