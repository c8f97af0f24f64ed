#pragma once
/// @file ipopt_problem.hpp
/// Adapters between the Hermite-Simpson transcription and Ipopt 3.11: the Ipopt::TNLP that serves it, and a
/// Journal that reads the derivative checker's report. Used by solve(); exposed for tests.

#include <string>
#include <vector>

#include <IpJournalist.hpp>
#include <IpTNLP.hpp>

#include "g2t/factory/ocp/ocp.hpp"
#include "g2t/factory/ocp/transcription.hpp"

namespace g2t::factory::ocp {

/// The NLP of transcription.hpp with the bounds of eq. (4) and a given starting point. After
/// OptimizeTNLP, solution() holds Ipopt's final point (also on failure).
class OcpTnlp : public Ipopt::TNLP {
 public:
  OcpTnlp(const HermiteSimpson& nlp, const OcpSpec& spec, const OcpOptions& options, std::vector<double> start);

  const std::vector<double>& solution() const { return solution_; }
  double finalObjective() const { return final_objective_; }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* z_L,
                         const Ipopt::Number* z_U, Ipopt::Index m, const Ipopt::Number* g,
                         const Ipopt::Number* lambda, Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  /// The stall stop of OcpOptions::stall_window: returns false (Ipopt stops) when it fires.
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization_size, Ipopt::Number alpha_du, Ipopt::Number alpha_pr,
                             Ipopt::Index ls_trials, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  const HermiteSimpson& nlp_;
  const OcpSpec& spec_;
  const OcpOptions& options_;
  std::vector<double> start_, solution_;
  double final_objective_ = 0.0;
  std::vector<double> infeasibility_;  // inf_pr per iteration (stall stop)
};

/// Collects the derivative checker's flagged entries. Ipopt prints one line per entry whose relative
/// error exceeds derivative_test_tol, starting with '*' and ending with "[ relative error ]", and a summary
/// line. Register with Jnlst()->AddJournal() before OptimizeTNLP; silent otherwise (prints nowhere).
class CheckerJournal : public Ipopt::Journal {
 public:
  CheckerJournal();

  int flagged() const { return flagged_; }           ///< entries marked '*'
  double maxRelativeError() const { return max_rel_; }  ///< largest bracketed error of flagged entries
  bool sawSummary() const { return saw_summary_; }     ///< the checker ran to its end
  int reportedErrors() const { return reported_errors_; }  ///< count from the summary line (0 if none)

 protected:
  void PrintImpl(Ipopt::EJournalCategory category, Ipopt::EJournalLevel level, const char* str) override;
  void PrintfImpl(Ipopt::EJournalCategory category, Ipopt::EJournalLevel level, const char* pformat,
                  va_list ap) override;
  void FlushBufferImpl() override {}

 private:
  void consumeLine(const std::string& line);
  std::string pending_;
  int flagged_ = 0;
  double max_rel_ = 0.0;
  bool saw_summary_ = false;
  int reported_errors_ = 0;
};

}  // namespace g2t::factory::ocp
