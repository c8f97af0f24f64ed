// Ipopt::TNLP over the Hermite-Simpson transcription, and the derivative-checker journal.
#include "g2t/factory/ocp/ipopt_problem.hpp"
#include "g2t/factory/ocp/initial_guess.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>

namespace g2t::factory::ocp {
namespace {

constexpr double kInfinity = 1e19;  // Ipopt's default nlp_{lower,upper}_bound_inf

}  // namespace

OcpTnlp::OcpTnlp(const HermiteSimpson& nlp, const OcpSpec& spec, const OcpOptions& options, std::vector<double> start)
    : nlp_(nlp), spec_(spec), options_(options), start_(std::move(start)), solution_(start_) {}

bool OcpTnlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                           IndexStyleEnum& index_style) {
  n = nlp_.numVariables();
  m = nlp_.numConstraints();
  nnz_jac_g = nlp_.jacobianPattern().nnz();
  nnz_h_lag = nlp_.hessianPattern().nnz();
  index_style = C_STYLE;
  return true;
}

bool OcpTnlp::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                              Ipopt::Number* g_l, Ipopt::Number* g_u) {
  const model::Limits& lim = spec_.limits;
  double bound[kVarsPerSample];
  std::fill(bound, bound + kVarsPerSample, kInfinity);
  bound[model::kBeta3] = lim.beta3_max;
  bound[model::kBeta2] = lim.beta2_max;
  bound[model::kAlpha] = lim.alphaBound();
  bound[model::kOmega] = lim.omega_max;
  bound[model::kStateDim] = lim.u_max;
  for (int j = 0; j < nlp_.samples(); ++j) {
    for (int l = 0; l < kVarsPerSample; ++l) {
      x_l[HermiteSimpson::index(j, l)] = -bound[l];
      x_u[HermiteSimpson::index(j, l)] = bound[l];
    }
  }
  const int last = nlp_.samples() - 1;
  for (int i = 0; i < model::kStateDim; ++i) {  // boundary conditions of eq. (4) as fixed variables
    x_l[HermiteSimpson::index(0, i)] = x_u[HermiteSimpson::index(0, i)] = spec_.x0(i);
    x_l[HermiteSimpson::index(last, i)] = x_u[HermiteSimpson::index(last, i)] = spec_.xf(i);
  }
  const TimeBounds tb = timeBounds(spec_, options_);
  x_l[nlp_.indexT()] = tb.lower;
  x_u[nlp_.indexT()] = tb.upper;
  std::fill(g_l, g_l + m, 0.0);
  std::fill(g_u, g_u + m, 0.0);
  return n == nlp_.numVariables();
}

bool OcpTnlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*,
                                 Ipopt::Number*, Ipopt::Index, bool init_lambda, Ipopt::Number*) {
  if (!init_x || init_z || init_lambda) return false;  // only primal starts are provided
  std::copy(start_.begin(), start_.begin() + n, x);
  return true;
}

bool OcpTnlp::eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  obj_value = nlp_.objective(x);
  return std::isfinite(obj_value);
}

bool OcpTnlp::eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  nlp_.objectiveGradient(x, grad_f);
  return true;
}

bool OcpTnlp::eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) {
  nlp_.constraints(x, g);
  return true;
}

bool OcpTnlp::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele_jac,
                         Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  if (values == nullptr) {
    const SparsityPattern& p = nlp_.jacobianPattern();
    std::copy(p.rows.begin(), p.rows.end(), iRow);
    std::copy(p.cols.begin(), p.cols.end(), jCol);
    return nele_jac == p.nnz();
  }
  nlp_.jacobianValues(x, values);
  return true;
}

bool OcpTnlp::eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
                     const Ipopt::Number* lambda, bool, Ipopt::Index nele_hess, Ipopt::Index* iRow,
                     Ipopt::Index* jCol, Ipopt::Number* values) {
  if (values == nullptr) {
    const SparsityPattern& p = nlp_.hessianPattern();
    std::copy(p.rows.begin(), p.rows.end(), iRow);
    std::copy(p.cols.begin(), p.cols.end(), jCol);
    return nele_hess == p.nnz();
  }
  nlp_.hessianValues(x, obj_factor, lambda, values);
  return true;
}

bool OcpTnlp::intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number inf_pr,
                                    Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                                    Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                                    Ipopt::IpoptCalculatedQuantities*) {
  const int w = options_.stall_window;
  if (w <= 0) return true;
  infeasibility_.push_back(inf_pr);
  const std::size_t k = infeasibility_.size() - 1;  // calls so far = Ipopt's iteration count (0 = the start)
  if (k < 2 * static_cast<std::size_t>(w) || !(inf_pr > kStallInfeasibility)) return true;
  return !(infeasibility_[k - static_cast<std::size_t>(w)] < kStallProgressFactor * inf_pr);
}

void OcpTnlp::finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                                const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*, const Ipopt::Number*,
                                Ipopt::Number obj_value, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  if (x != nullptr) solution_.assign(x, x + n);
  final_objective_ = obj_value;
}

// ---------------------------------------------------------------------------------------------------------

CheckerJournal::CheckerJournal() : Ipopt::Journal("g2t_derivative_checker", Ipopt::J_ITERSUMMARY) {}

void CheckerJournal::PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) {
  pending_ += str;
  std::size_t nl;
  while ((nl = pending_.find('\n')) != std::string::npos) {
    consumeLine(pending_.substr(0, nl));
    pending_.erase(0, nl + 1);
  }
}

void CheckerJournal::PrintfImpl(Ipopt::EJournalCategory category, Ipopt::EJournalLevel level, const char* pformat,
                                va_list ap) {
  va_list copy;
  va_copy(copy, ap);
  const int len = std::vsnprintf(nullptr, 0, pformat, copy);
  va_end(copy);
  if (len < 0) return;
  std::string buf(static_cast<std::size_t>(len) + 1, '\0');
  std::vsnprintf(buf.data(), buf.size(), pformat, ap);
  buf.resize(static_cast<std::size_t>(len));
  PrintImpl(category, level, buf.c_str());
}

void CheckerJournal::consumeLine(const std::string& line) {
  if (line.find("Derivative checker detected") != std::string::npos) {
    saw_summary_ = true;
    const std::size_t pos = line.find("detected") + 8;
    reported_errors_ = std::atoi(line.c_str() + pos);
    return;
  }
  if (line.find("No errors detected by derivative checker") != std::string::npos) {
    saw_summary_ = true;
    return;
  }
  const std::size_t first = line.find_first_not_of(' ');
  if (first == std::string::npos || line[first] != '*' || line.find('~') == std::string::npos) return;
  ++flagged_;
  const std::size_t open = line.rfind('['), close = line.rfind(']');
  if (open != std::string::npos && close != std::string::npos && close > open) {
    max_rel_ = std::max(max_rel_, std::abs(std::atof(line.c_str() + open + 1)));
  }
}

}  // namespace g2t::factory::ocp
