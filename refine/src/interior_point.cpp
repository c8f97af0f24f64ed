#include "interior_point.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <ctime>

namespace g2t::refine::detail {

const char* toString(IpmStatus s) {
  switch (s) {
    case IpmStatus::kConverged: return "converged";
    case IpmStatus::kAcceptable: return "converged to the acceptable level";
    case IpmStatus::kIterationLimit: return "iteration limit";
    case IpmStatus::kStalled: return "no progress towards feasibility (stalled)";
    case IpmStatus::kTimeLimit: return "time budget exhausted";
    case IpmStatus::kLineSearchFailed: return "line search failed";
    case IpmStatus::kFactorisationFailed: return "KKT factorisation failed";
    case IpmStatus::kNotFinite: return "non-finite values";
  }
  return "unknown";
}

namespace {
double cpuNow() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Index of `row` in column `col` of a CSC pattern.
int position(const std::vector<int>& col_ptr, const std::vector<int>& row_idx, int row, int col) {
  const auto b = row_idx.begin() + col_ptr[col], e = row_idx.begin() + col_ptr[col + 1];
  return static_cast<int>(std::lower_bound(b, e, row) - row_idx.begin());
}

struct Slacks {
  VectorXd sl, su;  // x - xl, xu - x (1 where the bound is infinite: unused)
};

Slacks slacks(const VectorXd& x, const NlpStructure& s) {
  Slacks r{VectorXd::Ones(s.n), VectorXd::Ones(s.n)};
  for (int i = 0; i < s.n; ++i) {
    if (std::isfinite(s.xl[i])) r.sl[i] = x[i] - s.xl[i];
    if (std::isfinite(s.xu[i])) r.su[i] = s.xu[i] - x[i];
  }
  return r;
}

/// -sum log(distance to each finite bound); the barrier term is mu times it.
double logBarrier(const VectorXd& x, const NlpStructure& s) {
  double b = 0.0;
  for (int i = 0; i < s.n; ++i) {
    if (std::isfinite(s.xl[i])) b -= std::log(x[i] - s.xl[i]);
    if (std::isfinite(s.xu[i])) b -= std::log(s.xu[i] - x[i]);
  }
  return b;
}

/// Largest step in (0, 1] keeping every bounded component at least (1 - tau) of its distance away.
double fractionToBoundary(const VectorXd& dist, const VectorXd& step_towards, double tau) {
  double a = 1.0;
  for (int i = 0; i < dist.size(); ++i) {
    if (step_towards[i] > 0.0) a = std::min(a, tau * dist[i] / step_towards[i]);
  }
  return a;
}
/// Rung r of the inertia-correction ladder used before any regularisation: 0, then 1e-4 x 100^(r - 1)
/// (computed by the same repeated products as the upward search, so the values are identical).
constexpr int kMaxRung = 13;  // 1e20
double rungValue(int r) {
  double d = r == 0 ? 0.0 : 1e-4;
  for (int i = 1; i < r; ++i) d *= 100.0;
  return d;
}

/// Smallest rung whose factorisation `factor_at` accepts, starting at `guess`: upwards while it fails;
/// downwards while the rung below still succeeds, the last success kept in `kkt` (stash / restore;
/// *restored tells that values assembled for a failed rung are left behind). The inertia (negative
/// eigenvalues) does not increase with dw (Weyl), so this is the rung an upward search from 0 finds, with
/// fewer factorisations when the guess is right. Returns -1 when no rung up to 1e20 succeeds.
template <class FactorAt>
int smallestRung(int guess, FactorAt& factor_at, KktSolver& kkt, bool* restored) {
  *restored = false;
  int r = std::clamp(guess, 0, kMaxRung);
  if (!factor_at(rungValue(r))) {
    while (++r <= kMaxRung)
      if (factor_at(rungValue(r))) return r;
    return -1;
  }
  for (; r > 0; --r) {
    kkt.stash();
    if (!factor_at(rungValue(r - 1))) {
      kkt.restore();
      *restored = true;
      return r;
    }
  }
  return r;
}
}  // namespace

void InteriorPoint::buildPattern(const NlpStructure& s) {
  const int N = s.n + s.m;
  // Entries by column (counting sort: Hessian, Jacobian transposed, diagonal), then sorted and made unique.
  std::vector<int> start(N + 1, 0);
  for (int c : s.hess_col) ++start[c + 1];
  for (int r : s.jac_row) ++start[s.n + r + 1];
  for (int i = 0; i < N; ++i) ++start[i + 1];
  for (int i = 0; i < N; ++i) start[i + 1] += start[i];
  std::vector<int> rows(start[N]), next(start.begin(), start.end() - 1);
  for (std::size_t k = 0; k < s.hess_row.size(); ++k) rows[next[s.hess_col[k]]++] = s.hess_row[k];
  for (std::size_t k = 0; k < s.jac_row.size(); ++k) rows[next[s.n + s.jac_row[k]]++] = s.jac_col[k];
  for (int i = 0; i < N; ++i) rows[next[i]++] = i;
  std::vector<int> col_ptr(1, 0), row_idx;
  row_idx.reserve(rows.size());
  for (int i = 0; i < N; ++i) {
    const auto b = rows.begin() + start[i], e = rows.begin() + start[i + 1];
    std::sort(b, e);
    row_idx.insert(row_idx.end(), b, std::unique(b, e));
    col_ptr.push_back(static_cast<int>(row_idx.size()));
  }
  kkt_.setPattern(N, col_ptr, row_idx);
  // Source entries go straight to their slots in the solver's permuted store.
  auto slotOf = [&](int row, int col) { return kkt_.slot(position(col_ptr, row_idx, row, col)); };
  hess_pos_.resize(s.hess_row.size());
  for (std::size_t k = 0; k < s.hess_row.size(); ++k) hess_pos_[k] = slotOf(s.hess_row[k], s.hess_col[k]);
  jac_pos_.resize(s.jac_row.size());
  for (std::size_t k = 0; k < s.jac_row.size(); ++k) jac_pos_[k] = slotOf(s.jac_col[k], s.n + s.jac_row[k]);
  diag_pos_.resize(N);
  for (int i = 0; i < N; ++i) diag_pos_[i] = slotOf(i, i);
  // Which source entry writes a slot first (the others add to it), and the slots no entry writes.
  std::vector<char> written(kkt_.values().size(), 0);
  auto split = [&](const std::vector<int>& pos, std::vector<int>& first, std::vector<int>& more) {
    first.clear();
    more.clear();
    for (std::size_t k = 0; k < pos.size(); ++k) {
      (written[pos[k]] ? more : first).push_back(static_cast<int>(k));
      written[pos[k]] = 1;
    }
  };
  split(hess_pos_, hess_first_, hess_more_);
  split(jac_pos_, jac_first_, jac_more_);
  unwritten_.clear();
  for (std::size_t p = 0; p < written.size(); ++p)
    if (!written[p]) unwritten_.push_back(static_cast<int>(p));
  key_n_ = s.n;
  key_m_ = s.m;
  key_jac_row_ = s.jac_row;
  key_jac_col_ = s.jac_col;
  key_hess_row_ = s.hess_row;
  key_hess_col_ = s.hess_col;
}

void InteriorPoint::assemble(const NlpStructure& s, const std::vector<double>& hess, const std::vector<double>& jac,
                             const VectorXd& sigma, double dw, double dc) {
  // The sums of zero-filling the store and adding every entry in order, without the fill: a slot's first
  // entry is added to 0.0, the later ones to the sum so far.
  if (hess.size() != hess_pos_.size() || jac.size() != jac_pos_.size())
    throw std::logic_error("refine: interior point: Hessian / Jacobian value counts differ from the analysed pattern");
  std::vector<double>& v = kkt_.values();
  for (const int p : unwritten_) v[p] = 0.0;
  for (const int k : hess_first_) v[hess_pos_[k]] = 0.0 + hess[k];
  for (const int k : hess_more_) v[hess_pos_[k]] += hess[k];
  for (const int k : jac_first_) v[jac_pos_[k]] = 0.0 + jac[k];
  for (const int k : jac_more_) v[jac_pos_[k]] += jac[k];
  diag_base_.resize(diag_pos_.size());
  for (std::size_t i = 0; i < diag_pos_.size(); ++i) diag_base_[i] = v[diag_pos_[i]];
  setDiagonal(s, sigma, dw, dc);
}

void InteriorPoint::setDiagonal(const NlpStructure& s, const VectorXd& sigma, double dw, double dc) {
  // The same sums as adding to the assembled diagonal; the off-diagonal values are left as they are.
  std::vector<double>& v = kkt_.values();
  for (int i = 0; i < s.n; ++i) v[diag_pos_[i]] = diag_base_[i] + (sigma[i] + dw);
  for (int i = 0; i < s.m; ++i) v[diag_pos_[s.n + i]] = diag_base_[s.n + i] - dc;
}

void InteriorPoint::solveRefined(const VectorXd& rhs, VectorXd& sol) {
  // LDL^T without pivoting on a badly scaled KKT matrix (barrier terms up to 1e10) can lose digits; up to
  // two steps of iterative refinement with the assembled matrix recover them where the residual exceeds
  // 1e-8 of the right-hand side. (Refining down to 1e-14 every time cost ~2 extra solves per step and
  // changed no iteration count on the benchmark's 63 refinements.)
  kkt_.solve(rhs, sol);
  ++solves_;
  for (int pass = 0; pass < 2; ++pass) {
    kkt_.residual(rhs, sol, refine_r_);
    if (refine_r_.lpNorm<Eigen::Infinity>() <= 1e-8 * std::max(1.0, rhs.lpNorm<Eigen::Infinity>())) break;
    kkt_.solve(refine_r_, refine_d_);
    ++solves_;
    sol += refine_d_;
  }
}

IpmResult InteriorPoint::solve(NlpProblem& problem, const VectorXd& x0, const IpmOptions& o, const IpmWarmStart* warm) {
  if (!(o.mu_init > 0.0) || !(o.mu_decrease > 0.0 && o.mu_decrease < 1.0)) {
    throw std::invalid_argument("interior point: mu_init = " + std::to_string(o.mu_init) + " must be > 0 and mu_decrease = " +
                                std::to_string(o.mu_decrease) + " in (0, 1)");
  }
  const NlpStructure& s = problem.structure();
  if (s.n != key_n_ || s.m != key_m_ || s.jac_row != key_jac_row_ || s.jac_col != key_jac_col_ ||
      s.hess_row != key_hess_row_ || s.hess_col != key_hess_col_) {
    buildPattern(s);
  }
  IpmResult res;
  VectorXd x = x0;
  for (int i = 0; i < s.n; ++i) {  // push inside the bounds
    const double l = s.xl[i], u = s.xu[i];
    if (std::isfinite(l) && std::isfinite(u)) {
      const double p = std::min(o.bound_push * std::max(1.0, std::abs(l)), 0.5 * o.bound_push * (u - l));
      const double q = std::min(o.bound_push * std::max(1.0, std::abs(u)), 0.5 * o.bound_push * (u - l));
      x[i] = std::clamp(x[i], l + p, u - q);
    } else if (std::isfinite(l)) {
      x[i] = std::max(x[i], l + o.bound_push * std::max(1.0, std::abs(l)));
    } else if (std::isfinite(u)) {
      x[i] = std::min(x[i], u - o.bound_push * std::max(1.0, std::abs(u)));
    }
  }
  double mu = warm ? warm->mu : o.mu_init;
  const double mu_min = o.tol_compl / 10.0;
  VectorXd y = VectorXd::Zero(s.m);
  Slacks sl = slacks(x, s);
  VectorXd zl = VectorXd::Zero(s.n), zu = VectorXd::Zero(s.n);
  for (int i = 0; i < s.n; ++i) {
    if (std::isfinite(s.xl[i])) zl[i] = std::min(o.bound_mult_init_max, mu / sl.sl[i]);
    if (std::isfinite(s.xu[i])) zu[i] = std::min(o.bound_mult_init_max, mu / sl.su[i]);
  }
  if (warm) {
    const int my = static_cast<int>(std::min<Eigen::Index>(warm->y.size(), s.m));
    y.head(my) = warm->y.head(my);
    for (int i = 0; i < std::min<int>(s.n, static_cast<int>(warm->zl.size())); ++i) {
      if (std::isfinite(s.xl[i]) && warm->zl[i] > 0.0) zl[i] = warm->zl[i];
      if (std::isfinite(s.xu[i]) && i < warm->zu.size() && warm->zu[i] > 0.0) zu[i] = warm->zu[i];
    }
  }
  VectorXd g(s.n), c(s.m), c_trial(s.m);
  std::vector<double> jac(s.jac_row.size()), hess(s.hess_row.size());
  int rescues = 0, acceptable_run = 0;
  double best_primal = kInf;  // smallest ||c||_inf so far (updated when it halves) and its iteration
  int best_primal_it = 0;
  bool dw_needed = false;
  double dw_last = 0.0, theta_max = 0.0, theta_min = 0.0;
  std::vector<std::pair<double, double>> filter;  // (theta, phi) pairs, reset when mu changes
  VectorXd barrier_x;  // the last point whose log barrier was computed, and that value
  double barrier_x_value = 0.0;
  bool barrier_known = false;
  auto jacT = [&](const VectorXd& v) {
    VectorXd r = VectorXd::Zero(s.n);
    for (std::size_t k = 0; k < jac.size(); ++k) r[s.jac_col[k]] += jac[k] * v[s.jac_row[k]];
    return r;
  };
  double t_eval = 0, t_hess = 0, t_fact = 0, t_solve = 0, t_ls = 0;
  int n_fact = 0;
  solves_ = 0;
  for (int it = 0;; ++it) {
    double t0 = cpuNow();
    res.objective = problem.objective(x, &g);
    problem.constraints(x, c, &jac);
    t_eval += cpuNow() - t0;
    if (!std::isfinite(res.objective) || !c.allFinite() || !g.allFinite()) {
      res.status = IpmStatus::kNotFinite;
      break;
    }
    const VectorXd jty = jacT(y);  // J^T y, used by the dual infeasibility and the step's right-hand side
    const VectorXd grad_lag = g + jty - zl + zu;
    res.primal_inf = c.lpNorm<Eigen::Infinity>();
    res.dual_inf = grad_lag.lpNorm<Eigen::Infinity>();
    const double zsum = zl.lpNorm<1>() + zu.lpNorm<1>() + y.lpNorm<1>();
    const double sd = std::max(100.0, zsum / std::max(1, s.n + s.m)) / 100.0;
    auto complementarity = [&](double target) {
      double e = 0.0;
      for (int i = 0; i < s.n; ++i) {
        if (std::isfinite(s.xl[i])) e = std::max(e, std::abs(sl.sl[i] * zl[i] - target));
        if (std::isfinite(s.xu[i])) e = std::max(e, std::abs(sl.su[i] * zu[i] - target));
      }
      return e;
    };
    res.iterations = it;
    if (res.primal_inf <= o.tol_primal && res.dual_inf / sd <= o.tol_dual && complementarity(0.0) <= o.tol_compl) {
      res.status = IpmStatus::kConverged;
      break;
    }
    // Acceptable level (Ipopt's acceptable_*): feasible to tol_primal and nearly optimal for a few
    // iterations in a row. A refined path is checked independently afterwards anyway.
    acceptable_run = (res.primal_inf <= o.tol_primal && res.dual_inf / sd <= o.acceptable_dual &&
                      complementarity(0.0) <= o.acceptable_compl) ? acceptable_run + 1 : 0;
    if (acceptable_run >= o.acceptable_iterations) {
      res.status = IpmStatus::kAcceptable;
      break;
    }
    if (it >= o.max_iterations) {
      res.status = IpmStatus::kIterationLimit;
      break;
    }
    if (std::chrono::steady_clock::now() > o.deadline) {
      res.status = IpmStatus::kTimeLimit;
      break;
    }
    if (res.primal_inf < 0.5 * best_primal) {
      best_primal = res.primal_inf;
      best_primal_it = it;
    }
    if (o.stall_iterations > 0 && it - best_primal_it >= o.stall_iterations && best_primal > o.stall_primal) {
      res.status = IpmStatus::kStalled;
      break;
    }
    // Barrier update (possibly several times when the barrier problem is already solved): linear, without
    // Ipopt's superlinear mu^1.5 (refine/README.md, "Solver").
    while (mu > mu_min &&
           std::max({res.dual_inf / sd, res.primal_inf, complementarity(mu)}) <= 10.0 * mu) {
      mu = std::max(mu_min, o.mu_decrease * mu);
      filter.clear();
    }
    t0 = cpuNow();
    problem.hessian(x, y, hess);
    t_hess += cpuNow() - t0;
    t0 = cpuNow();
    VectorXd sigma(s.n);
    for (int i = 0; i < s.n; ++i) {
      sigma[i] = (std::isfinite(s.xl[i]) ? zl[i] / sl.sl[i] : 0.0) + (std::isfinite(s.xu[i]) ? zu[i] / sl.su[i] : 0.0);
    }
    // Inertia correction: the KKT matrix must have exactly m negative eigenvalues.
    // After an iteration that needed a regularisation, start at half of it rather than at 0 (one
    // factorisation less per iteration while the Hessian stays indefinite; Ipopt tries 0 first). Half,
    // not Ipopt's third: on bench_refine's 63 refinements 6 % fewer factorisations (2696 -> 2536) for
    // 0.5 % more iterations (2078 -> 2089); a fifth or 1/1.5 gave more of one or the other. When that
    // half fails, the next trial is 3x it (1.5 dw_last), not Ipopt's 8x: a smaller regularisation, fewer
    // iterations (bench_refine seeds 1 / 2 / 3: 1800 / 2191 / 2627 -> 1695 / 1910 / 2003, factorisations
    // 2382 / 2827 / 3351 -> 2311 / 2566 / 2671; 2x: 1704 / 1880 / 2101 iterations, 2400 / 2544 / 2858
    // factorisations; 4x and 6x in between).
    double dw = dw_needed ? std::max(1e-20, dw_last / 2.0) : 0.0;  // (when dw_last > 0)
    // Dual regularisation -dc I (Ipopt's delta_c base value). Without pivoting, a constraint row ordered
    // before its variables has the pivot -dc and the solve's error grows like eps / dc: 1e-8 rather than
    // 1e-9 saves a quarter of the iterative-refinement solves at the same iteration medians and costs
    // (bench_refine, 63 refinements, seeds 1 / 2 / 3: 1963 / 2053 / 2874 -> 1953 / 2350 / 2700 iterations,
    // the changes all in a few slow parking-lot cases, both ways); 1e-7 perturbs the steps (seed 1: 2060).
    const double dc = 1e-8;
    bool assembled = false;  // this iteration's Hessian and Jacobian are in the solver's store
    auto factorAt = [&](double d) {
      if (assembled) {
        setDiagonal(s, sigma, d, dc);
      } else {
        assemble(s, hess, jac, sigma, d, dc);
        assembled = true;
      }
      ++n_fact;
      int neg = -1;
      return kkt_.factor(&neg) && neg == s.m;
    };
    const int fact_before = n_fact;
    bool factored = false;
    if (dw_last == 0.0) {
      // No regularisation yet in this solve: the smallest rung of 0, 1e-4, 1e-2, ... (x100) that gives the
      // inertia, searched from the rung the first iteration of the last solve of this kind needed.
      const int guess = it == 0 ? first_rung_[warm != nullptr] : 0;
      bool restored = false;
      const int rung = smallestRung(guess, factorAt, kkt_, &restored);
      factored = rung >= 0;
      if (factored) {
        dw = rungValue(rung);
        if (it == 0) first_rung_[warm != nullptr] = rung;
        if (restored) setDiagonal(s, sigma, dw, dc);  // the residuals of solveRefined use the stored values
      }
    } else {
      for (int attempt = 0; attempt < 40 && dw <= 1e20; ++attempt) {
        if ((factored = factorAt(dw))) break;
        // A failed dw_last / 2 (the first trial) brackets the need in (dw_last / 2, ~dw_last]: 3x it, not 8x.
        const double growth = attempt == 0 && dw > 0.0 ? 3.0 : 8.0;
        dw = dw == 0.0 ? std::max(1e-20, dw_last / 2.0) : growth * dw;
      }
    }
    if (!factored) {
      res.status = IpmStatus::kFactorisationFailed;
      break;
    }
    if (dw > 0.0) dw_last = dw;
    dw_needed = dw > 0.0;
    t_fact += cpuNow() - t0;
    t0 = cpuNow();
    VectorXd rhs(s.n + s.m), sol;
    VectorXd bgrad = g;  // gradient of the barrier objective
    for (int i = 0; i < s.n; ++i) {
      if (std::isfinite(s.xl[i])) bgrad[i] -= mu / sl.sl[i];
      if (std::isfinite(s.xu[i])) bgrad[i] += mu / sl.su[i];
    }
    rhs.head(s.n) = -(bgrad + jty);
    rhs.tail(s.m) = -c;
    solveRefined(rhs, sol);
    t_solve += cpuNow() - t0;
    t0 = cpuNow();
    const VectorXd dx = sol.head(s.n), dy = sol.tail(s.m);
    VectorXd dzl = VectorXd::Zero(s.n), dzu = VectorXd::Zero(s.n);
    for (int i = 0; i < s.n; ++i) {
      if (std::isfinite(s.xl[i])) dzl[i] = mu / sl.sl[i] - zl[i] - zl[i] / sl.sl[i] * dx[i];
      if (std::isfinite(s.xu[i])) dzu[i] = mu / sl.su[i] - zu[i] + zu[i] / sl.su[i] * dx[i];
    }
    const double tau = std::max(0.99, 1.0 - mu);
    VectorXd bound_dist(2 * s.n), towards(2 * s.n);
    for (int i = 0; i < s.n; ++i) {
      bound_dist[i] = std::isfinite(s.xl[i]) ? sl.sl[i] : kInf;
      towards[i] = std::isfinite(s.xl[i]) ? -dx[i] : 0.0;
      bound_dist[s.n + i] = std::isfinite(s.xu[i]) ? sl.su[i] : kInf;
      towards[s.n + i] = std::isfinite(s.xu[i]) ? dx[i] : 0.0;
    }
    const double alpha_max = fractionToBoundary(bound_dist, towards, tau);
    VectorXd zcat(2 * s.n), dzcat(2 * s.n);
    zcat << zl, zu;
    dzcat << -dzl, -dzu;
    for (int i = 0; i < s.n; ++i) {
      if (!std::isfinite(s.xl[i])) { zcat[i] = kInf; dzcat[i] = 0.0; }
      if (!std::isfinite(s.xu[i])) { zcat[s.n + i] = kInf; dzcat[s.n + i] = 0.0; }
    }
    const double alpha_z = fractionToBoundary(zcat, dzcat, tau);
    // Filter line search (Waechter & Biegler 2006, without the restoration phase): a trial point is taken
    // when it sufficiently reduces the constraint violation theta or the barrier objective phi and is not
    // dominated by the filter; near feasibility with a descent direction it must satisfy Armijo on phi.
    const double theta = c.lpNorm<1>();
    // The log barrier at x is the one of the trial point accepted last iteration (the same bits of x).
    if (!(barrier_known && x.size() == barrier_x.size() && std::equal(x.begin(), x.end(), barrier_x.begin())))
      barrier_x_value = logBarrier(x, s);
    const double phi = res.objective + mu * barrier_x_value;
    const double dphi = bgrad.dot(dx);
    if (filter.empty()) {
      theta_max = 1e4 * std::max(1.0, theta);
      theta_min = 1e-4 * std::max(1.0, theta);
    }
    double alpha = alpha_max;
    bool accepted = false, f_type = false;
    VectorXd x_trial;
    auto acceptable = [&](const VectorXd& xt, double a, bool* f_step) {
      const double f_trial = problem.objective(xt, nullptr);
      problem.constraints(xt, c_trial, nullptr);
      const double theta_t = c_trial.lpNorm<1>();
      const double b_t = logBarrier(xt, s);
      barrier_x = xt;
      barrier_x_value = b_t;
      barrier_known = true;
      const double phi_t = f_trial + mu * b_t;
      if (!std::isfinite(phi_t) || !std::isfinite(theta_t) || theta_t > theta_max) return false;
      for (const auto& [ft, fp] : filter) {
        if (theta_t >= ft && phi_t >= fp) return false;
      }
      const bool switching = dphi < 0.0 && std::pow(-a * dphi, 2.3) * std::pow(a, 1.0 - 2.3) > std::pow(theta, 1.1);
      if (theta <= theta_min && switching) {
        *f_step = true;
        return phi_t <= phi + 1e-4 * a * dphi;
      }
      *f_step = false;
      return theta_t <= (1.0 - 1e-5) * theta || phi_t <= phi - 1e-8 * theta;
    };
    x_trial = x + alpha * dx;
    accepted = acceptable(x_trial, alpha, &f_type);
    if (!accepted && c_trial.lpNorm<1>() >= theta) {
      // Second-order correction of the full step (Maratos effect): one extra solve with the same
      // factorisation, aimed at the constraint values after the step.
      VectorXd rhs_soc = rhs, sol_soc;
      rhs_soc.tail(s.m) = -(alpha_max * c + c_trial);
      solveRefined(rhs_soc, sol_soc);
      const VectorXd dx_soc = sol_soc.head(s.n);
      VectorXd towards_soc(2 * s.n);
      for (int i = 0; i < s.n; ++i) {
        towards_soc[i] = std::isfinite(s.xl[i]) ? -dx_soc[i] : 0.0;
        towards_soc[s.n + i] = std::isfinite(s.xu[i]) ? dx_soc[i] : 0.0;
      }
      const double a_soc = fractionToBoundary(bound_dist, towards_soc, tau);
      const VectorXd x_soc = x + a_soc * dx_soc;
      if (acceptable(x_soc, alpha_max, &f_type)) {
        accepted = true;
        x_trial = x_soc;
      }
    }
    for (int ls = 0; ls < 40 && !accepted; ++ls) {
      alpha *= 0.5;
      x_trial = x + alpha * dx;
      accepted = acceptable(x_trial, alpha, &f_type);
    }
    if (accepted && !f_type) filter.emplace_back((1.0 - 1e-5) * theta, phi - 1e-8 * theta);
    if (!accepted) {
      // No restoration phase: take the shortest trial step, forget the filter (a non-monotone rescue),
      // a limited number of times.
      if (++rescues > o.max_rescues) {
        res.status = IpmStatus::kLineSearchFailed;
        break;
      }
      filter.clear();
      x_trial = x + alpha * dx;
    }
    t_ls += cpuNow() - t0;
    if (o.trace && alpha_max < 0.5) {
      int worst = -1;
      double a = 1.0;
      for (int i = 0; i < 2 * s.n; ++i)
        if (towards[i] > 0.0 && tau * bound_dist[i] / towards[i] < a) a = tau * bound_dist[i] / towards[i], worst = i;
      std::fprintf(stderr, "  step limited by %s bound of variable %d (dist %.2e, step %.2e)\n", worst < s.n ? "lower" : "upper",
                   worst % s.n, bound_dist[worst], towards[worst]);
    }
    if (o.trace)
      std::fprintf(stderr, "it %3d f %.6f pr %.2e du %.2e mu %.1e dw %.1e a %.2e amax %.2e az %.2e fact %d\n", it,
                   res.objective, res.primal_inf, res.dual_inf / sd, mu, dw, alpha, alpha_max, alpha_z, n_fact - fact_before);
    x = x_trial;
    y += alpha * dy;
    zl += alpha_z * dzl;
    zu += alpha_z * dzu;
    sl = slacks(x, s);
    for (int i = 0; i < s.n; ++i) {  // keep the duals near the central path (Ipopt's kappa_Sigma)
      if (std::isfinite(s.xl[i])) zl[i] = std::clamp(zl[i], mu / (1e10 * sl.sl[i]), 1e10 * mu / sl.sl[i]);
      if (std::isfinite(s.xu[i])) zu[i] = std::clamp(zu[i], mu / (1e10 * sl.su[i]), 1e10 * mu / sl.su[i]);
    }
  }
  if (o.trace)
    std::fprintf(stderr, "ipm cpu ms: eval %.1f hessian %.1f factor %.1f (%d) solve %.1f line search %.1f; %d solves\n", t_eval,
                 t_hess, t_fact, n_fact, t_solve, t_ls, solves_);
  res.x = x;
  res.y = y;
  res.zl = zl;
  res.zu = zu;
  res.mu = mu;
  return res;
}

}  // namespace g2t::refine::detail
