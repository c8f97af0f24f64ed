#pragma once
/// @file ocp.hpp
/// The optimal-control problem of eq. (4) of Ljungqvist et al.: steer the general 2-trailer from one
/// circular equilibrium configuration to another in forward motion (v = +1), minimising
///   integral_0^T (10 omega^2 + u^2) dt  +  time_weight * T
/// subject to the model of eq. (1) extended by alpha' = omega, omega' = u, and the path bounds
/// |beta3| <= beta3_max, |beta2| <= beta2_max, |alpha| <= 0.8 alpha_max, |omega| <= omega_max, |u| <= u_max.
/// Backward primitives are made by the caller from forward solutions (Theorem 1); this never solves v = -1.
///
/// Transcription: separated Hermite-Simpson collocation on N uniform intervals (states and controls at
/// knots and midpoints are variables, u quadratic through knot-mid-knot), exact first and second derivatives,
/// solved by Ipopt (MUMPS) with an exact sparse Lagrangian Hessian.
///
/// Units: metres and radians. "Time" t is the distance travelled by the truck's rear axle (|v| = 1 after time
/// scaling), so T is in metres, omega in rad/m, u in rad/m^2. Positions are in the world frame of x0/xf.
///
/// Threading: Ipopt 3.11 + MUMPS is not thread-safe. Call solve() from one thread per process at a time
/// (the factory uses worker processes). The library keeps no global mutable state of its own.

#include <string>
#include <vector>

#include "g2t/model/kinematics.hpp"
#include "g2t/model/vehicle.hpp"

namespace g2t::factory::ocp {

/// What to solve: the rig and the two end states (x3, y3, theta3, beta3, beta2, alpha, omega).
/// Both ends should be equilibria of eq. (3) with omega = 0 (eq. (4)); omega != 0 is rejected. theta3 is
/// taken as given (unwrapped): xf.theta3 = theta0 + 2 pi means a full turn, not "no turn".
struct OcpSpec {
  model::Geometry geometry;
  model::Limits limits;
  model::State<double> x0 = model::State<double>::Zero();
  model::State<double> xf = model::State<double>::Zero();
};

/// Shape part of the initial guess (see initial_guess.hpp).
enum class GuessShape {
  kLinear,     ///< beta3, beta2, alpha linear in time between the end equilibria
  kCurvature,  ///< the equilibrium (eq. 3) of the guessed path's local curvature, clamped inside the bounds
};

/// The initial guess: a cubic Hermite curve for (x3, y3) between the end poses, T = its length.
struct GuessSettings {
  GuessShape shape = GuessShape::kCurvature;
  /// Multiplies the Hermite tangent length chord / cos^2(dtheta / 4), which makes the curve close to a
  /// circular arc when the end poses lie on one (dtheta = xf.theta3 - x0.theta3). 1 = that arc.
  double tangent_scale = 1.0;
};

/// How to solve it. Every default was measured on the paper rig (see the factory's OCP report).
struct OcpOptions {
  /// Collocation intervals N (>= 2). More intervals: more accurate re-integration, slower solves
  /// (roughly linear in N). 40 meets the factory's 1e-3 m / 1e-3 rad re-integration criterion for
  /// lattice-sized primitives (up to ~60 m of travel) with margin.
  int intervals = 40;
  /// Weight of the final time T (per metre) added to the paper's objective. 0 = the paper's objective.
  /// Positive values shorten manoeuvres at the price of more steering effort.
  double time_weight = 0.0;
  /// Hard bounds on T, metres of truck travel (T_min > 0). The bounds Ipopt sees are tightened further:
  /// from below by chord / (largest trailer speed per unit truck speed), which no path can beat; from above
  /// by T_max_factor * (length of the guessed curve), see below.
  double T_min = 1.0;
  double T_max = 200.0;
  /// Upper bound on T relative to the guessed curve's length. Needed because the paper's objective (with
  /// time_weight = 0) keeps decreasing along ever longer, wider paths for large turns (a 180-degree turn
  /// runs to any T_max given); too small a factor rejects manoeuvres that need a detour.
  double T_max_factor = 1.5;
  /// Ipopt's convergence tolerance `tol` (scaled NLP error). Tighter costs about one Newton step;
  /// looser risks defects that break the re-integration criterion.
  double tol = 1e-8;
  /// Ipopt's `constr_viol_tol`: largest collocation defect accepted at convergence (m or rad). The
  /// re-integration error sums N defects, so this must be well below 1e-3 / N.
  double constr_viol_tol = 1e-9;
  /// Ipopt's `acceptable_tol` / `acceptable_iter`: stop with "solved to acceptable level" after this many
  /// consecutive iterates within the looser tolerance (its constraint violation stays bounded by
  /// acceptable_constr_viol_tol). Saves iterations on problems that stall near a solution.
  double acceptable_tol = 1e-6;
  double acceptable_constr_viol_tol = 1e-8;
  int acceptable_iter = 5;
  /// Iteration cap. On 107 feasible lattice-like targets the converged solves took median 13, at most 36
  /// iterations; hopeless ones otherwise wander for hundreds (~3 ms each). Too low a cap rejects hard but
  /// feasible primitives.
  int max_iter = 60;
  /// Stall stop (0 = off): from iteration 2 W on, a solve whose primal infeasibility (Ipopt's inf_pr) is
  /// still above kStallInfeasibility and has not halved over the last W = stall_window iterations is
  /// stopped as hopeless (Ipopt status User_Requested_Stop; converged = false). Measured on the paper
  /// library (W = 10): every OCP that converges has inf_pr < 1e-2 by iteration 20 and then falls by
  /// orders of magnitude per few iterations; the 31 that fail plateau at 4e-3..3e-1 until max_iter. The
  /// stop catches all 31 (61 % of their iterations saved) and no converging one. Deterministic, like
  /// max_iter.
  int stall_window = 0;
  /// CPU-time cap per solve, seconds (Ipopt's `max_cpu_time`). A backstop for max_iter on a loaded machine.
  double max_cpu_time_s = 0.5;
  /// Ipopt's barrier update. "monotone" measured 20-30 % faster than "adaptive" on feasible targets and it
  /// declares local infeasibility sooner; "adaptive" can be more robust from poor starting points.
  std::string mu_strategy = "monotone";
  /// MUMPS workspace over its estimate, percent (Ipopt's mumps_mem_percent, default 1000). Ipopt 3.11
  /// re-allocates it every factorisation; 10 measured ~25 % faster. Ipopt enlarges it when short.
  int mumps_mem_percent = 10;
  /// Ipopt's print_level on stdout. 0 = silent (no banner either). Non-zero only for debugging.
  int print_level = 0;
  /// The starting point. Decides speed and success more than any Ipopt setting.
  GuessSettings guess;
  /// Run Ipopt's derivative checker (`derivative_test second-order`) before solving and record the
  /// largest relative error it reports in OcpResult::max_derivative_error. Slow: tests only.
  bool derivative_test = false;
  /// Relative error above which the derivative checker reports an entry (Ipopt's derivative_test_tol).
  double derivative_test_tol = 1e-4;
};

/// The outcome of one solve. Samples are the 2N+1 knots and midpoints, in time order.
/// The infeasibility above which the stall stop (OcpOptions::stall_window) may end a solve (m or rad: the
/// largest collocation defect), and the least decrease over its window that counts as progress.
constexpr double kStallInfeasibility = 1e-3;
constexpr double kStallProgressFactor = 2.0;

struct OcpResult {
  bool converged = false;   ///< Ipopt reported Solve_Succeeded or Solved_To_Acceptable_Level
  int ipopt_status = 0;     ///< Ipopt::ApplicationReturnStatus as int
  bool infeasible = false;  ///< Ipopt converged to a point of local infeasibility
  int iterations = 0;
  double objective = 0.0;   ///< value of the objective at the returned point
  double T = 0.0;           ///< final time, metres of truck travel
  double solve_time_s = 0.0;  ///< wall-clock time of the whole call (set-up + Ipopt)
  int intervals = 0;          ///< N used
  std::vector<double> t;      ///< 2N+1 sample times, metres of truck travel, t[2k] = k T / N
  std::vector<double> states; ///< (2N+1) x 7 row-major, state index model::StateIndex
  std::vector<double> u;      ///< 2N+1 controls, rad/m^2
  double max_derivative_error = 0.0;  ///< largest relative error reported by the derivative checker
  int derivative_errors = 0;          ///< number of entries the derivative checker flagged

  /// The state at sample j (0 <= j <= 2N).
  model::State<double> state(int j) const;
};

/// Throws std::invalid_argument naming the first bad value (non-finite or out-of-bound end states,
/// omega != 0 at an end, N < 2, T_min <= 0, T_min >= T_max, non-positive tolerances, bad rig).
void validate(const OcpSpec& spec, const OcpOptions& options);

/// Solves eq. (4). Throws std::invalid_argument for bad arguments (see validate()); solver failures are
/// returned (converged = false) with Ipopt's status, never thrown.
OcpResult solve(const OcpSpec& spec, const OcpOptions& options = {});

/// The control at time t (m) as the transcription defines it: on interval k the quadratic through
/// (t_k, u_2k), (t_k + h/2, u_2k+1), (t_k + h, u_2k+2). t is clamped to [0, T]. For verifiers.
double controlAt(const OcpResult& result, double t);

}  // namespace g2t::factory::ocp
