#include "kkt_solver.hpp"

#include <cholmod.h>

#include <cmath>
#include <cstring>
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
  col_ptr_ = col_ptr;
  row_idx_ = row_idx;
  values_.assign(row_idx.size(), 0.0);
  cholmod_sparse a = view(n_, col_ptr_, row_idx_, values_);
  factor_ = cholmod_analyze(&a, common_);
  if (!factor_ || common_->status < CHOLMOD_OK) throw std::runtime_error("refine: CHOLMOD could not analyse the KKT pattern");
}

bool KktSolver::factor(const std::vector<double>& values, int* negative) {
  values_ = values;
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
  bd.x = const_cast<double*>(b.data());
  bd.xtype = CHOLMOD_REAL;
  bd.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* xd = cholmod_solve(CHOLMOD_A, factor_, &bd, common_);
  if (!xd) throw std::runtime_error("refine: CHOLMOD solve failed");
  x = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(xd->x), n_);
  cholmod_free_dense(&xd, common_);
}

}  // namespace g2t::refine::detail
