// solve(): validate, build the transcription and the guess, configure a silent Ipopt, run, read back.
#include <algorithm>
#include <chrono>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include "g2t/factory/ocp/initial_guess.hpp"
#include "g2t/factory/ocp/ipopt_problem.hpp"
#include "g2t/factory/ocp/ocp.hpp"

namespace g2t::factory::ocp {
namespace {

/// Every option is set explicitly so that an ipopt.opt file or changed defaults cannot alter results.
void configure(Ipopt::OptionsList& opt, const OcpOptions& o) {
  opt.SetStringValue("sb", "yes");  // no banner
  opt.SetIntegerValue("print_level", o.print_level);
  opt.SetStringValue("print_user_options", "no");
  opt.SetStringValue("hessian_approximation", "exact");
  opt.SetStringValue("linear_solver", "mumps");
  opt.SetStringValue("mu_strategy", o.mu_strategy);
  opt.SetIntegerValue("mumps_mem_percent", o.mumps_mem_percent);
  opt.SetNumericValue("tol", o.tol);
  opt.SetNumericValue("constr_viol_tol", o.constr_viol_tol);
  opt.SetNumericValue("acceptable_tol", o.acceptable_tol);
  opt.SetNumericValue("acceptable_constr_viol_tol", o.acceptable_constr_viol_tol);
  opt.SetIntegerValue("acceptable_iter", o.acceptable_iter);
  opt.SetIntegerValue("max_iter", o.max_iter);
  opt.SetNumericValue("max_cpu_time", o.max_cpu_time_s);
  if (o.derivative_test) {
    opt.SetStringValue("derivative_test", "second-order");
    opt.SetNumericValue("derivative_test_tol", o.derivative_test_tol);
    // Check at a small random perturbation of the starting point: the default radius (10) could move beta2
    // next to +-pi/2, where tan() makes finite differences meaningless.
    opt.SetNumericValue("point_perturbation_radius", 0.05);
  }
}

void readBack(const HermiteSimpson& nlp, const std::vector<double>& z, OcpResult& r) {
  const int S = nlp.samples();
  r.intervals = nlp.intervals();
  r.T = z[nlp.indexT()];
  r.t.resize(S);
  r.u.resize(S);
  r.states.resize(static_cast<std::size_t>(S) * model::kStateDim);
  for (int j = 0; j < S; ++j) {
    r.t[j] = r.T * j / (S - 1);
    for (int i = 0; i < model::kStateDim; ++i) r.states[model::kStateDim * j + i] = z[HermiteSimpson::index(j, i)];
    r.u[j] = z[HermiteSimpson::index(j, model::kStateDim)];
  }
  r.t.back() = r.T;
}

}  // namespace

OcpResult solve(const OcpSpec& spec, const OcpOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  validate(spec, options);
  const HermiteSimpson nlp(spec.geometry, options.intervals, options.time_weight);
  Ipopt::SmartPtr<OcpTnlp> tnlp = new OcpTnlp(nlp, spec, options, initialGuess(nlp, spec, options, options.guess));

  // No console journal unless asked for: nothing reaches stdout, and no file is ever opened.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(options.print_level > 0);
  configure(*app->Options(), options);
  Ipopt::SmartPtr<CheckerJournal> checker;
  if (options.derivative_test) {
    checker = new CheckerJournal();
    app->Jnlst()->AddJournal(Ipopt::GetRawPtr(checker));
  }

  OcpResult r;
  Ipopt::ApplicationReturnStatus status = app->Initialize("");  // "" = do not read ipopt.opt
  if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(tnlp);
  r.ipopt_status = static_cast<int>(status);
  r.converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  r.infeasible = status == Ipopt::Infeasible_Problem_Detected;
  if (Ipopt::IsValid(app->Statistics())) r.iterations = app->Statistics()->IterationCount();
  readBack(nlp, tnlp->solution(), r);
  r.objective = nlp.objective(tnlp->solution().data());
  if (Ipopt::IsValid(checker)) {
    r.max_derivative_error = checker->maxRelativeError();
    r.derivative_errors = std::max(checker->flagged(), checker->reportedErrors());
    if (!checker->sawSummary()) r.derivative_errors = std::max(r.derivative_errors, 1);  // checker did not run
  }
  r.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return r;
}

}  // namespace g2t::factory::ocp
