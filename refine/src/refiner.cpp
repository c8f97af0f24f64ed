#include "g2t/refine/refiner.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <functional>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "footprint_check.hpp"
#include "g2t/model/equilibrium.hpp"
#include "g2t/model/integrate.hpp"
#include "g2t/runtime/deadline.hpp"
#include "interior_point.hpp"
#include "shooting.hpp"
#include "transcription.hpp"
#include "warm_start.hpp"

namespace g2t::refine {

const char* toString(RefineStatus s) {
  switch (s) {
    case RefineStatus::kRefined: return "refined";
    case RefineStatus::kFailed: return "failed";
    case RefineStatus::kOff: return "off";
  }
  return "unknown";
}

namespace {
/// Largest number of (chord or rejected) Gauss-Newton steps of the shooting correction: the long reversing
/// segments need up to ~15 from the coarse first attempt's collocation error (0.4-0.8 m).
constexpr int kShootingSteps = 16;

double cpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}
}  // namespace

struct Refiner::Workspace {
  detail::InteriorPoint ipm;
  std::unique_ptr<detail::OccupancyRows> rows;  ///< the map of the current refine() call
};

namespace {
using detail::StateArray;
using Eigen::VectorXd;

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

/// The collocation grid: intervals per segment, nominal steps and the time of every point.
struct Grid {
  std::vector<detail::Segment> segments;
  std::vector<int> first_interval;  ///< per segment
  int N = 0;
  std::vector<int> seg_of_point;    ///< per point (2N + 1)
  std::vector<double> tau;          ///< time within its segment
  std::vector<double> t_from_start, t_to_goal;
};

// Collocation intervals of at most `step_backward` / `step_forward` m on backward / forward segments.
Grid makeGrid(const std::vector<detail::LatticeSegment>& segs, double step_backward, double step_forward,
              double backward_factor) {
  Grid g;
  double total = 0.0;
  for (const auto& s : segs) total += s.duration();
  for (const auto& s : segs) {
    detail::Segment d;
    const double step = s.direction > 0 ? step_forward : step_backward;
    d.intervals = std::max(2, static_cast<int>(std::ceil(s.duration() / step)));
    const double h0 = s.duration() / d.intervals;
    d.v = s.direction;
    d.factor = s.direction < 0 ? backward_factor : 1.0;
    d.h_lo = 0.2 * h0;
    d.h_hi = std::max(2.0 * h0, h0 + 0.25);
    g.first_interval.push_back(g.N);
    g.N += d.intervals;
    g.segments.push_back(d);
  }
  g.seg_of_point.resize(2 * g.N + 1);
  g.tau.resize(2 * g.N + 1);
  g.t_from_start.resize(2 * g.N + 1);
  g.t_to_goal.resize(2 * g.N + 1);
  double t0 = 0.0;
  for (std::size_t j = 0; j < g.segments.size(); ++j) {
    const double h0 = segs[j].duration() / g.segments[j].intervals;
    for (int i = 0; i < g.segments[j].intervals; ++i) {
      const int k = g.first_interval[j] + i;
      for (int half = 0; half < 2; ++half) {
        const int p = 2 * k + half;
        g.seg_of_point[p] = static_cast<int>(j);
        g.tau[p] = (i + 0.5 * half) * h0;
        g.t_from_start[p] = t0 + g.tau[p];
      }
    }
    t0 += segs[j].duration();
  }
  g.seg_of_point[2 * g.N] = static_cast<int>(g.segments.size()) - 1;
  g.tau[2 * g.N] = segs.back().duration();
  g.t_from_start[2 * g.N] = total;
  for (int p = 0; p <= 2 * g.N; ++p) g.t_to_goal[p] = total - g.t_from_start[p];
  return g;
}

/// The steering bound at a point: alpha_margin * alpha_max, relaxed near a start (goal) whose steering
/// (plus the overshoot its rate implies) lies beyond it, shrinking at half the largest rate.
double alphaBoundAt(const model::Limits& L, double alpha0, double omega0, double alpha_goal, double t_start, double t_goal) {
  double b = L.alphaBound();
  const double overshoot = (alpha0 * omega0 > 0.0) ? omega0 * omega0 / (2.0 * L.u_max) : 0.0;
  const double peak0 = std::min(L.alpha_max, std::abs(alpha0) + overshoot + 1e-3);
  if (peak0 > b) b = std::max(b, peak0 - 0.5 * L.omega_max * t_start);
  const double peak1 = std::min(L.alpha_max, std::abs(alpha_goal) + 1e-3);
  if (peak1 > L.alphaBound()) b = std::max(b, peak1 - 0.5 * L.omega_max * t_goal);
  return b;
}

StateArray goalState(const model::Geometry& g, const runtime::GoalPose& goal) {
  const model::Equilibrium e = model::equilibrium(g, goal.alpha_e);
  return {goal.x3, goal.y3, goal.theta3, e.beta3e, e.beta2e, goal.alpha_e, 0.0};
}

double unwrapNear(double theta, double reference) { return reference + std::remainder(theta - reference, 2 * M_PI); }

/// The warm start at every point: the lattice trajectory with the start offset blended out over the first
/// blend_m of the first segment and the goal offset blended in over the last blend_m of the last.
std::vector<StateArray> warmStates(const std::vector<detail::LatticeSegment>& segs, const Grid& g,
                                   const StateArray& start, const StateArray& goal, double blend_m) {
  std::vector<StateArray> w(2 * g.N + 1);
  StateArray ds, dg;
  for (int i = 0; i < 7; ++i) ds[i] = start[i] - segs.front().x.front()[i];
  for (int i = 0; i < 7; ++i) dg[i] = goal[i] - segs.back().x.back()[i];
  const double T0 = segs.front().duration(), T1 = segs.back().duration();
  const int last = static_cast<int>(segs.size()) - 1;
  for (int p = 0; p <= 2 * g.N; ++p) {
    const int j = g.seg_of_point[p];
    w[p] = segs[j].stateAt(g.tau[p]);
    if (j == 0 && g.tau[p] < std::min(T0, blend_m)) {
      const double f = 1.0 - g.tau[p] / std::min(T0, blend_m);
      for (int i = 0; i < 7; ++i) w[p][i] += f * ds[i];
    }
    const double to_end = T1 - g.tau[p];
    if (j == last && to_end < std::min(T1, blend_m)) {
      const double f = 1.0 - to_end / std::min(T1, blend_m);
      for (int i = 0; i < 7; ++i) w[p][i] += f * dg[i];
    }
  }
  return w;
}

/// Replaces the warm start's steering chain (alpha, omega at every point, u per interval) by the
/// consistent chain closest to it (fitSteeringChain): the lattice steering resampled on the collocation
/// grid satisfies its collocation defects only approximately (up to ~1 rad/m in omega where a grid
/// interval straddles the primitives' control switches), which costs the interior point many iterations.
void setConsistentSteering(const std::vector<detail::LatticeSegment>& segs, const Grid& g, const detail::Transcription& tr,
                           const StateArray& s0, const StateArray& g0, double u_max, VectorXd& x0) {
  using detail::Transcription;
  std::vector<double> h(g.N), a_ref(g.N + 1), w_ref(g.N + 1), u_ref(g.N);
  std::vector<int> zero;
  for (int k = 0; k < g.N; ++k) {
    h[k] = x0[tr.hOffset(tr.segmentOf(k))];
    u_ref[k] = std::clamp(segs[g.seg_of_point[2 * k + 1]].controlAt(g.tau[2 * k + 1]), -u_max, u_max);
    if (k > 0 && tr.segmentOf(k) != tr.segmentOf(k - 1)) zero.push_back(k);
  }
  for (int k = 0; k <= g.N; ++k) {
    a_ref[k] = x0[Transcription::pointOffset(2 * k) + 5];
    w_ref[k] = x0[Transcription::pointOffset(2 * k) + 6];
  }
  const detail::SteeringChain c = detail::fitSteeringChain(h, a_ref, w_ref, u_ref, s0[5], s0[6], g0[5], zero, 0.01);
  for (int k = 0; k <= g.N; ++k) {
    x0[Transcription::pointOffset(2 * k) + 5] = c.alpha[k];
    x0[Transcription::pointOffset(2 * k) + 6] = c.omega[k];
  }
  for (int k = 0; k < g.N; ++k) {
    // Midpoints from the separated Hermite-Simpson equations, which the chain satisfies exactly.
    const int m = Transcription::pointOffset(2 * k + 1);
    x0[m + 5] = 0.5 * (c.alpha[k] + c.alpha[k + 1]) + h[k] / 8.0 * (c.omega[k] - c.omega[k + 1]);
    x0[m + 6] = 0.5 * (c.omega[k] + c.omega[k + 1]);
    x0[Transcription::uOffset(k)] = c.u[k];
  }
}

/// Corridor rows of one point from its warm-start body rectangles.
void addCorridorRows(const model::VehicleParams& v, const detail::OccupancyRows& grid, const RefineOptions& o, int point,
                     const StateArray& w, double extra_margin, bool all_rows, std::vector<detail::CornerRow>& rows) {
  const model::BodyPoses<double> b = model::bodyPoses<double>(v.geometry, w[0], w[1], w[2], w[3], w[4]);
  const model::BodyRect* rect[3] = {&v.footprint.trailer, &v.footprint.dolly, &v.footprint.truck};
  const model::Point<double> origin[3] = {b.trailer_axle, b.dolly_axle, b.truck_rear_axle};
  const double heading[3] = {b.theta3, b.theta2, b.theta1};
  const double margin = o.corridor_margin_m;
  for (int body = 0; body < 3; ++body) {
    detail::SafeBox box;
    if (!detail::growSafeBox(*rect[body], origin[body], heading[body], grid, o.box_step_m, o.box_max_growth_m, &box)) continue;
    // The margin is taken only out of the room the box grew by: a side against an obstacle stays at the
    // warm-start rectangle (which the lattice search found free).
    const model::BodyRect& R = *rect[body];
    // A tightened point (extra_margin > 0, after a failed footprint check) shrinks every side, also
    // those against an obstacle: the body must then keep clear of it between the points too.
    const double lo[2] = {box.a_lo + std::min(margin, R.x_min - box.a_lo) + extra_margin,
                          box.b_lo + std::min(margin, -0.5 * R.width - box.b_lo) + extra_margin};
    const double hi[2] = {box.a_hi - std::min(margin, box.a_hi - R.x_max) - extra_margin,
                          box.b_hi - std::min(margin, box.b_hi - 0.5 * R.width) - extra_margin};
    const double hw = 0.5 * R.width;
    for (int corner = 0; corner < 4; ++corner) {
      // The corner's warm-start coordinates in the box frame (the box is aligned with the body).
      const double at[2] = {(corner == 1 || corner == 2) ? R.x_max : R.x_min, corner >= 2 ? hw : -hw};
      for (int axis = 0; axis < 2; ++axis) {
        if (!(lo[axis] < hi[axis])) continue;
        // Rows far inside their box are left out: a corner rarely moves that far, and if it does the
        // footprint check finds it and the re-solve includes every row near there.
        const double room = std::min(at[axis] - lo[axis], hi[axis] - at[axis]);
        if (!all_rows && room > o.corridor_activation_m) continue;
        rows.push_back({point, body, corner, axis, box.ox, box.oy, box.psi, lo[axis], hi[axis]});
      }
    }
  }
}

/// The trust region's half-width at truck travel t from the start: trust_m times the start factor within
/// trust_region_start_m, falling linearly to trust_m over the next trust_region_start_taper_m.
double trustHalfWidth(const RefineOptions& o, double trust_m, double t) {
  const double past = t - o.trust_region_start_m;
  if (past < 0.0) return o.trust_region_start_factor * trust_m;
  if (past >= o.trust_region_start_taper_m) return trust_m;
  return trust_m * (1.0 + (o.trust_region_start_factor - 1.0) * (1.0 - past / o.trust_region_start_taper_m));
}

/// After a solve that did not converge: the points whose trailer axle ended within 10 % of the trust
/// region's half-width of its bound. Every point within widen_m of truck travel (nominal times) of one
/// gets twice the base half-width `trust_m`. Returns whether any point was widened.
bool widenTrustRegion(const detail::Transcription& tr, const detail::IpmResult& ir, const Grid& g, double trust_m,
                      bool trace, std::vector<double>& trust) {
  const detail::OcpData& d = tr.data();
  if (d.xy_ref.empty()) return false;
  constexpr double widen_m = 5.0;
  std::vector<int> held;
  for (int p = 1; p < 2 * g.N; ++p) {
    const int o = detail::Transcription::pointOffset(p);
    for (int a = 0; a < 2; ++a) {
      if (std::abs(ir.x[o + a] - d.xy_ref[2 * p + a]) > 0.9 * d.trust_m[p]) held.push_back(p);
    }
  }
  bool any = false;
  for (int p = 1; p < 2 * g.N; ++p) {
    for (int q : held) {
      if (std::abs(g.t_from_start[p] - g.t_from_start[q]) <= widen_m && trust[p] < 2.0 * trust_m) {
        trust[p] = 2.0 * trust_m;
        any = true;
      }
    }
  }
  if (trace) std::fprintf(stderr, "trust region: %zu point bounds held, widened %s\n", held.size(), any ? "yes" : "no");
  return any;
}

/// What re-simulating the solution's controls gave.
struct Simulation {
  std::vector<runtime::PathSample> path;
  StateArray end{};
  double cost = 0.0;
  std::string problem;                 ///< first bound violation, empty if none
  /// Samples whose steering exceeds its bound: (truck-travel time, excess in rad). When every
  /// violation is of this kind, `problem` names the first of them and the solve can be tightened.
  std::vector<std::pair<double, double>> steering_over;
  bool only_steering = true;           ///< no violation other than steering_over
  std::vector<double> collision_times; ///< truck-travel times of colliding samples
};

/// Samples and checks the path of `controls` from `start`: `states` holds the state after every RK4
/// substep (check_step_m) of its integration, as correctByShooting's last pass gave them.
Simulation simulate(const schema::Library& lib, const std::vector<ControlPiece>& controls, const StateArray& start,
                    const std::vector<StateArray>& states, const RefineOptions& o,
                    const std::function<double(double)>& alpha_bound, const detail::OccupancyRows& grid) {
  Simulation sim;
  const model::VehicleParams& veh = lib.vehicle;
  model::State<double> x;
  for (int i = 0; i < 7; ++i) x[i] = start[i];
  double t = 0.0;
  auto sample = [&](int dir) {
    runtime::PathSample s;
    s.x3 = x[0], s.y3 = x[1], s.theta3 = x[2], s.beta3 = x[3], s.beta2 = x[4], s.alpha = x[5];
    s.direction = static_cast<int8_t>(dir);
    s.s_m = sim.path.empty() ? 0.0 : sim.path.back().s_m + std::hypot(x[0] - sim.path.back().x3, x[1] - sim.path.back().y3);
    if (!sim.path.empty()) sim.cost += (dir < 0 ? lib.cost.backward_factor : 1.0) * (s.s_m - sim.path.back().s_m);
    sim.path.push_back(s);
    const model::Limits& L = veh.limits;
    const double tol = 1e-6;
    std::string other;
    if (std::abs(x[3]) > L.beta3_max + tol) other = "beta3 = " + fmt(x[3]) + " rad beyond its bound";
    else if (std::abs(x[4]) > L.beta2_max + tol) other = "beta2 = " + fmt(x[4]) + " rad beyond its bound";
    else if (std::abs(x[6]) > L.omega_max + tol) other = "steering rate " + fmt(x[6]) + " rad/m beyond omega_max";
    if (!other.empty()) sim.only_steering = false;
    if (std::abs(x[5]) > alpha_bound(t) + tol) {
      sim.steering_over.emplace_back(t, std::abs(x[5]) - alpha_bound(t));
      if (sim.problem.empty()) sim.problem = "steering " + fmt(x[5]) + " rad beyond its bound " + fmt(alpha_bound(t));
    }
    if (sim.problem.empty()) sim.problem = other;
    if (!detail::poseFree(veh, x.head<5>(), grid)) sim.collision_times.push_back(t);
  };
  int dir_prev = 0;
  std::size_t next = 0;  // into states
  for (const ControlPiece& c : controls) {
    if (c.direction != dir_prev) {
      if (dir_prev != 0) sim.cost += lib.cost.direction_switch_cost;
      sample(c.direction);  // the cusp appears as the last sample of one segment and the first of the next
      dir_prev = c.direction;
    }
    if (std::abs(c.u) > veh.limits.u_max + 1e-6) {
      sim.only_steering = false;
      if (sim.problem.empty()) sim.problem = "steering acceleration beyond u_max";
    }
    const int n = std::max(1, static_cast<int>(std::ceil(c.duration_m / o.check_step_m)));
    const double h = c.duration_m / n;
    if (next + n > states.size()) throw std::logic_error("refine: fewer integrated states than the controls need");
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < 7; ++j) x[j] = states[next][j];
      ++next;
      t += h;
      sample(c.direction);
    }
  }
  if (next != states.size()) throw std::logic_error("refine: more integrated states than the controls need");
  for (int i = 0; i < 7; ++i) sim.end[i] = x[i];
  return sim;
}

void goalErrors(const StateArray& end, const StateArray& goal, double* pos, double* ang) {
  *pos = std::hypot(end[0] - goal[0], end[1] - goal[1]);
  *ang = std::max({std::abs(std::remainder(end[2] - goal[2], 2 * M_PI)), std::abs(end[3] - goal[3]),
                   std::abs(end[4] - goal[4]), std::abs(end[5] - goal[5])});
}

/// True once `deadline` has passed; res is then failed and its reason says so (once, after any earlier one).
bool pastDeadline(std::chrono::steady_clock::time_point deadline, double budget_s, RefineResult& res) {
  if (std::chrono::steady_clock::now() <= deadline) return false;
  res.status = RefineStatus::kFailed;
  const std::string why = "the time budget of " + fmt(budget_s) + " s (max_time_s) is exhausted";
  if (res.reason.find(why) == std::string::npos) res.reason = res.reason.empty() ? why : res.reason + "; then " + why;
  return true;
}
}  // namespace

Refiner::Refiner(const schema::Library& lib, const RefineOptions& o)
    : lib_(&lib), options_(o), ws_(std::make_unique<Workspace>()) {
  const std::pair<const char*, double> positive[] = {{"step_m", o.step_m},
                                                     {"step_forward_m", o.step_forward_m},
                                                     {"box_step_m", o.box_step_m},
                                                     {"check_step_m", o.check_step_m},
                                                     {"goal_tolerance_m", o.goal_tolerance_m},
                                                     {"goal_tolerance_rad", o.goal_tolerance_rad}};
  for (const auto& [name, v] : positive) {
    if (!(std::isfinite(v) && v > 0.0)) throw std::invalid_argument(std::string("refine: ") + name + " = " + fmt(v) + " must be positive");
  }
  if (!(o.w_omega >= 0.0 && o.w_u > 0.0)) throw std::invalid_argument("refine: w_omega must be >= 0 and w_u > 0");
  if (!(o.corridor_margin_m >= 0.0 && o.box_max_growth_m >= 0.0)) throw std::invalid_argument("refine: negative corridor margin or growth");
  if (!(o.max_time_s > 0.0)) throw std::invalid_argument("refine: max_time_s = " + fmt(o.max_time_s) + " must be positive (+inf: no budget)");
  if (!(o.trust_region_m > 0.0)) throw std::invalid_argument("refine: trust_region_m = " + fmt(o.trust_region_m) + " must be positive");
  if (!(o.trust_region_start_m >= 0.0))
    throw std::invalid_argument("refine: trust_region_start_m = " + fmt(o.trust_region_start_m) + " must be >= 0");
  if (!(o.trust_region_start_taper_m >= 0.0 && std::isfinite(o.trust_region_start_taper_m)))
    throw std::invalid_argument("refine: trust_region_start_taper_m = " + fmt(o.trust_region_start_taper_m) + " must be finite and >= 0");
  if (!(o.trust_region_start_factor >= 1.0))
    throw std::invalid_argument("refine: trust_region_start_factor = " + fmt(o.trust_region_start_factor) + " must be >= 1");
  if (o.lattice_candidates < 0) throw std::invalid_argument("refine: lattice_candidates = " + std::to_string(o.lattice_candidates) + " must be >= 0");
}

Refiner::~Refiner() = default;

RefineResult Refiner::refine(const runtime::OccupancyGrid& grid, const runtime::VehicleState& start,
                             const runtime::GoalPose& goal, const std::vector<runtime::PlannedMotion>& motions,
                             double lattice_cost) {
  return refine(grid, start, goal, motions, lattice_cost,
                runtime::detail::deadlineAfter(std::chrono::steady_clock::now(), options_.max_time_s));
}

RefineResult Refiner::refine(const runtime::OccupancyGrid& grid, const runtime::VehicleState& start,
                             const runtime::GoalPose& goal, const std::vector<runtime::PlannedMotion>& motions,
                             double lattice_cost, std::chrono::steady_clock::time_point deadline) {
  const auto t_begin = std::chrono::steady_clock::now();
  const double cpu_begin = cpuMs();
  RefineResult res;
  res.status = RefineStatus::kFailed;
  res.start = start;
  res.lattice_cost = lattice_cost;
  const schema::Library& lib = *lib_;
  const model::VehicleParams& veh = lib.vehicle;
  auto finish = [&]() {
    res.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_begin).count();
    res.cpu_ms = cpuMs() - cpu_begin;
    return res;
  };
  try {
    if (std::string p = runtime::startStateProblem(start, veh); !p.empty()) return res.reason = "invalid start: " + p, finish();
    if (std::string p = runtime::goalPoseProblem(goal, veh); !p.empty()) return res.reason = "invalid goal: " + p, finish();
    const std::vector<detail::LatticeSegment> segs = detail::latticeSegments(lib, motions);
    StateArray s0 = {start.x3, start.y3, start.theta3, start.beta3, start.beta2, start.alpha, start.omega};
    StateArray g0 = goalState(veh.geometry, goal);
    s0[2] = unwrapNear(s0[2], segs.front().x.front()[2]);
    g0[2] = unwrapNear(g0[2], segs.back().x.back()[2]);
    {  // offsets to the lattice path, reported if refinement fails
      const StateArray& a = segs.front().x.front();
      const StateArray& b = segs.back().x.back();
      goalErrors(a, s0, &res.start_error_m, &res.start_error_rad);
      goalErrors(b, g0, &res.goal_error_m, &res.goal_error_rad);
    }
    ws_->rows = std::make_unique<detail::OccupancyRows>(grid);
    if (!detail::poseFree(veh, Eigen::Map<const model::Pose<double>>(s0.data()), *ws_->rows)) {
      return res.reason = "the start's footprint is in collision or outside the map", finish();
    }
    if (!detail::poseFree(veh, Eigen::Map<const model::Pose<double>>(g0.data()), *ws_->rows)) {
      return res.reason = "the goal's footprint is in collision or outside the map", finish();
    }
    RefineResult first;
    for (int attempt = 0; attempt < 2 && !pastDeadline(deadline, options_.max_time_s, res); ++attempt) {
      // A second attempt when the first does not converge or misses the goal: a finer discretisation (0.7 x
      // the step) and twice the trust region.
      if (attempt == 1) {
        first = res;
        res.iterations = first.iterations;
      }
      if (solveOnGrid(segs, s0, g0, attempt == 0 ? 1.0 : 0.7,
                      attempt == 0 ? options_.trust_region_m : 2.0 * options_.trust_region_m, deadline, res)) {
        return finish();
      }
      if (options_.trace) std::fprintf(stderr, "attempt %d failed: %s\n", attempt, res.reason.c_str());
      if (attempt == 0 && res.reason.find("collides") != std::string::npos) break;
    }
    return finish();
  } catch (const std::exception& e) {
    res.status = RefineStatus::kFailed;
    res.reason = e.what();
    return finish();
  }
}

bool Refiner::solveOnGrid(const std::vector<detail::LatticeSegment>& segs,
                          const std::array<double, 7>& s0, const std::array<double, 7>& g0, double scale, double trust_m,
                          std::chrono::steady_clock::time_point deadline, RefineResult& res) {
  const schema::Library& lib = *lib_;
  const model::VehicleParams& veh = lib.vehicle;
  const detail::OccupancyRows& rows = *ws_->rows;
  auto finish = [&]() { return res.status == RefineStatus::kRefined; };
  {
    const Grid g = makeGrid(segs, scale * options_.step_m, scale * options_.step_forward_m, lib.cost.backward_factor);
    const std::vector<StateArray> warm = warmStates(segs, g, s0, g0, 15.0);
    const std::vector<StateArray> lattice = warmStates(segs, g, segs.front().x.front(), segs.back().x.back(), 15.0);
    auto alpha_bound_at_point = [&](int p) {
      return alphaBoundAt(veh.limits, s0[5], s0[6], g0[5], g.t_from_start[p], g.t_to_goal[p]);
    };
    const double total = g.t_from_start.back();
    const std::function<double(double)> alpha_bound_at_time = [&](double t) {
      return alphaBoundAt(veh.limits, s0[5], s0[6], g0[5], t, total - t);
    };
    detail::OcpData d;
    d.vehicle = veh;
    d.segments = g.segments;
    d.start = s0;
    d.goal = g0;
    d.w_omega = options_.w_omega;
    d.w_u = options_.w_u;
    d.beta3_bound = veh.limits.beta3_max - options_.joint_backoff_rad;
    d.beta2_bound = veh.limits.beta2_max - options_.joint_backoff_rad;
    for (int p = 0; p <= 2 * g.N; ++p) d.alpha_bound.push_back(alpha_bound_at_point(p) - options_.steering_backoff_rad);
    // Near the start the warm start's blended offset (heading, joint angles) can need more lateral room to
    // be driven out than elsewhere (refine/README.md, "Trust region").
    d.trust_m.resize(2 * g.N + 1);
    for (int p = 0; p <= 2 * g.N; ++p) d.trust_m[p] = trustHalfWidth(options_, trust_m, g.t_from_start[p]);
    bool widened = false;  // the trust region is widened at most once per grid
    for (int p = 0; p <= 2 * g.N; ++p) d.xy_ref.insert(d.xy_ref.end(), {warm[p][0], warm[p][1]});
    std::vector<double> extra(2 * g.N + 1, 0.0);
    VectorXd x_prev;  // solution of the previous (looser) solve
    // Its duals (leading rows and variables) and final barrier: a re-solve continues from where that
    // solve ended instead of from a cold dual start (mu_0 = IpmOptions::mu_init, y = 0); bench_refine: the re-solved
    // variants take 3-40 % fewer iterations (refine/README.md).
    detail::IpmWarmStart duals_prev;
    auto keepForResolve = [&](const detail::IpmResult& ir, const detail::Transcription& tr) {
      x_prev = ir.x;
      duals_prev.y = ir.y.head(tr.coreConstraints());
      duals_prev.zl = ir.zl.head(tr.coreVariables());
      duals_prev.zu = ir.zu.head(tr.coreVariables());
      duals_prev.mu = ir.mu;
    };
    for (int round = 0; round <= options_.max_tightenings; ++round) {
      const double c_boxes = cpuMs();
      d.corners.clear();
      for (int p = 1; p < 2 * g.N; ++p) {
        // Boxes grow from the warm start's bodies; where those are not free (the start or goal offset
        // blended in), from the lattice path's (free by the search).
        auto free = [&](const StateArray& q) { return detail::poseFree(veh, Eigen::Map<const model::Pose<double>>(q.data()), rows); };
        StateArray ref = warm[p];
        if (!free(ref)) {
          if (g.t_from_start[p] < 3.0 && free(s0)) ref = s0;
          else if (g.t_to_goal[p] < 3.0 && free(g0)) ref = g0;
          else ref = lattice[p];
        }
        addCorridorRows(veh, rows, options_, p, ref, extra[p], extra[p] > 0.0, d.corners);
      }
      detail::Transcription tr(d);
      const double c_ipm = cpuMs();
      VectorXd x0 = VectorXd::Zero(tr.structure().n);
      if (x_prev.size() >= tr.coreVariables()) {
        x0.head(tr.coreVariables()) = x_prev.head(tr.coreVariables());
      } else {
        for (int p = 0; p <= 2 * g.N; ++p)
          for (int i = 0; i < 7; ++i) x0[detail::Transcription::pointOffset(p) + i] = warm[p][i];
        for (std::size_t j = 0; j < g.segments.size(); ++j) x0[tr.hOffset(static_cast<int>(j))] = segs[j].duration() / g.segments[j].intervals;
        setConsistentSteering(segs, g, tr, s0, g0, veh.limits.u_max, x0);
      }
      tr.fillSlacks(x0);
      if (x_prev.size() == 0) res.lattice_objective = tr.objective(x0, nullptr);
      if (options_.trace) {
        VectorXd c0;
        tr.constraints(x0, c0, nullptr);
        Eigen::Index worst;
        c0.cwiseAbs().maxCoeff(&worst);
        std::fprintf(stderr, "warm start: n %d m %d corners %zu, worst row %ld of %ld: %.3e\n", tr.structure().n,
                     tr.structure().m, d.corners.size(), static_cast<long>(worst), static_cast<long>(c0.size()), c0[worst]);
      }
      detail::IpmOptions io;
      io.max_iterations = options_.max_iterations;
      io.deadline = deadline;
      io.trace = options_.trace;
      const detail::IpmResult ir = ws_->ipm.solve(tr, x0, io, x_prev.size() > 0 ? &duals_prev : nullptr);
      res.iterations += ir.iterations;
      const double c_post = cpuMs();
      if (options_.trace) {
        VectorXd c1;
        tr.constraints(ir.x, c1, nullptr);
        for (int r = 0; r < c1.size(); ++r)
          if (std::abs(c1[r]) > 1e-4) std::fprintf(stderr, "  row %d (of %d, N %d): %.3e\n", r, (int)c1.size(), g.N, c1[r]);
      }
      res.max_violation = ir.primal_inf;
      const std::vector<double> trust_before = d.trust_m;
      if (ir.status == detail::IpmStatus::kTimeLimit) {
        pastDeadline(deadline, options_.max_time_s, res);
        return finish();
      }
      if (ir.status != detail::IpmStatus::kConverged && ir.status != detail::IpmStatus::kAcceptable &&
          options_.trust_region_widening && !widened &&
          widenTrustRegion(tr, ir, g, trust_m, options_.trace, d.trust_m)) {
        // Stopped with the trailer held at the trust region: re-solve from there with it widened where it
        // held (once, not counted as a tightening), instead of the finer second attempt.
        widened = true;
        keepForResolve(ir, tr);
        for (int p = 1; p < 2 * g.N; ++p) {
          if (d.trust_m[p] == trust_before[p]) continue;
          for (int a = 0; a < 2; ++a) {
            const int v = detail::Transcription::pointOffset(p) + a;
            duals_prev.zl[v] = duals_prev.zu[v] = 0.0;  // the bound moved: a cold multiplier
          }
        }
        --round;
        continue;
      }
      if (ir.status != detail::IpmStatus::kConverged && ir.status != detail::IpmStatus::kAcceptable) {
        res.reason = std::string("the interior-point solver stopped: ") + detail::toString(ir.status) + " after " +
                     std::to_string(ir.iterations) + " iterations (constraint violation " + fmt(ir.primal_inf) + ")";
        return finish();
      }
      res.refined_objective = ir.objective;
      // Truck-travel time of every point on the solution's own step lengths (the re-simulation's clock):
      // the nominal grid times drift from it by the change of h_j, metres over a long segment.
      std::vector<double> t_sol(2 * g.N + 1);
      {
        double t0 = 0.0;
        for (std::size_t j = 0; j < g.segments.size(); ++j) {
          const double h = ir.x[tr.hOffset(static_cast<int>(j))];
          for (int i = 0; i < g.segments[j].intervals; ++i) {
            const int k = g.first_interval[j] + i;
            t_sol[2 * k] = t0 + i * h;
            t_sol[2 * k + 1] = t0 + (i + 0.5) * h;
          }
          t0 += g.segments[j].intervals * h;
        }
        t_sol[2 * g.N] = t0;
      }
      std::vector<ControlPiece> controls;
      for (int k = 0; k < g.N; ++k) {
        const int j = tr.segmentOf(k);
        controls.push_back({static_cast<int>(g.segments[j].v), ir.x[tr.hOffset(j)], ir.x[detail::Transcription::uOffset(k)]});
      }
      std::vector<StateArray> states;  // the integration at the corrected controls, every check_step_m
      {  // remove the collocation's truncation error on the exact dynamics
        std::vector<detail::ShootingPiece> pieces;
        for (int k = 0; k < g.N; ++k) {
          const bool sw = k + 1 < g.N && tr.segmentOf(k + 1) != tr.segmentOf(k);
          pieces.push_back({controls[k].direction, controls[k].duration_m, controls[k].u, sw});
        }
        double residual = 0.0;
        const int steps =
            detail::correctByShooting(veh.geometry, s0, g0, options_.check_step_m, kShootingSteps, 1e-8, pieces, &residual, &states);
        if (options_.trace) std::fprintf(stderr, "shooting: %d chord steps, residual %.1e\n", steps, residual);
        for (int k = 0; k < g.N; ++k) controls[k].u = pieces[k].u;
        // Not converged: the re-simulated end would miss the goal by about the residual, and a steering or
        // corridor tightening re-solve of this attempt did not bring it back (refine/README.md).
        if (residual > std::min(options_.goal_tolerance_m, options_.goal_tolerance_rad)) {
          res.reason = "the shooting correction did not converge: residual " + fmt(residual) + " after " + std::to_string(steps) + " steps";
          return finish();
        }
      }
      const double c_sim = cpuMs();
      const Simulation sim = simulate(lib, controls, s0, states, options_, alpha_bound_at_time, rows);
      if (options_.trace)
        std::fprintf(stderr, "cpu ms: boxes+setup %.1f ipm %.1f shooting %.1f simulate %.1f\n", c_ipm - c_boxes, c_post - c_ipm,
                     c_sim - c_post, cpuMs() - c_sim);
      goalErrors(sim.end, g0, &res.goal_error_m, &res.goal_error_rad);
      res.start_error_m = std::hypot(ir.x[0] - s0[0], ir.x[1] - s0[1]);
      res.start_error_rad = 0.0;
      for (int i = 2; i < 6; ++i) res.start_error_rad = std::max(res.start_error_rad, std::abs(ir.x[i] - s0[i]));
      if (!sim.problem.empty()) {
        res.reason = "re-simulated path violates a bound: " + sim.problem + " after " + std::to_string(round) + " tightenings";
        if (!sim.only_steering || round == options_.max_tightenings) return finish();
        // Only the steering exceeds its bound (the shooting correction moved it, or it peaked between
        // points): lower the bound at the points within 1.5 m of every violation by its excess plus the
        // back-off, and re-solve from this solution - much cheaper than the finer second attempt.
        std::vector<double> lower(2 * g.N + 1, 0.0);
        for (const auto& [tv, excess] : sim.steering_over) {
          for (int p = 1; p < 2 * g.N; ++p) {
            if (std::abs(t_sol[p] - tv) <= 1.5) lower[p] = std::max(lower[p], excess + options_.steering_backoff_rad);
          }
        }
        // (never below half the bound: a degenerate [0, 0] range would leave the interior point no interior)
        for (int p = 1; p < 2 * g.N; ++p) d.alpha_bound[p] = std::max(0.5 * d.alpha_bound[p], d.alpha_bound[p] - lower[p]);
        if (options_.trace) std::fprintf(stderr, "steering tightened: %s at t %.2f\n", sim.problem.c_str(), sim.steering_over.front().first);
        keepForResolve(ir, tr);
        continue;
      }
      if (res.goal_error_m > options_.goal_tolerance_m || res.goal_error_rad > options_.goal_tolerance_rad ||
          std::abs(sim.end[6]) > options_.goal_tolerance_rad) {
        res.reason = "re-simulated path misses the goal by " + fmt(res.goal_error_m) + " m / " + fmt(res.goal_error_rad) + " rad";
        return finish();
      }
      if (!sim.collision_times.empty()) {
        res.reason = "refined path collides at truck travel " + fmt(sim.collision_times.front()) + " m after " +
                     std::to_string(round) + " corridor tightenings";
        if (options_.trace) {
          for (double tc : sim.collision_times) {
            int rows_near = 0;
            for (const auto& r : d.corners)
              if (std::abs(g.t_from_start[r.point] - tc) < 1.0) ++rows_near;
            std::fprintf(stderr, "collision at t %.2f, corner rows within 1 m: %d\n", tc, rows_near);
          }
        }
        // The points are chosen by their nominal grid times (g.t_from_start), not by t_sol: choosing them
        // by the solution's own times (where the collision is) made parking-lot variant 13's re-solves
        // stall (137 -> 501 iterations on bench_refine); refine/README.md.
        for (double tc : sim.collision_times) {
          for (int p = 1; p < 2 * g.N; ++p) {
            if (std::abs(g.t_from_start[p] - tc) <= 1.5) extra[p] = std::min(extra[p] + 0.05, 0.3);
          }
        }
        keepForResolve(ir, tr);
        continue;
      }
      res.status = RefineStatus::kRefined;
      res.reason.clear();
      res.refined_cost = sim.cost;
      res.path = sim.path;
      res.controls = std::move(controls);
      return finish();
    }
    return finish();
  }
}

namespace {
/// Lattice states near a pose, in the order they are tried: `nearest` (what the planner snaps to), then
/// the positions one and two lattice steps ahead of and behind the pose along its heading (same heading
/// and steering index as `nearest`), duplicates and `nearest` itself left out, at most `count` of them.
std::vector<runtime::LatticeState> candidatesNear(const schema::Library& lib, const runtime::LatticeState& nearest,
                                                 double x3, double y3, double theta3, int count) {
  std::vector<runtime::LatticeState> out;
  const double r = lib.lattice.resolution_m;
  for (double d : {1.0, -1.0, 2.0, -2.0}) {
    if (static_cast<int>(out.size()) >= count) break;
    runtime::LatticeState c = nearest;
    c.x = static_cast<int32_t>(std::lround((x3 + d * r * std::cos(theta3)) / r));
    c.y = static_cast<int32_t>(std::lround((y3 + d * r * std::sin(theta3)) / r));
    if (c == nearest || std::find(out.begin(), out.end(), c) != out.end()) continue;
    out.push_back(c);
  }
  return out;
}
}  // namespace

RefinedPlan planAndRefine(runtime::Planner& planner, Refiner* refiner, const runtime::OccupancyGrid& grid,
                          const runtime::VehicleState& start, const runtime::GoalPose& goal) {
  RefinedPlan out;
  const schema::Library& lib = planner.context().library();
  const model::VehicleParams& veh = lib.vehicle;
  if (std::string p = runtime::startStateProblem(start, veh); !p.empty()) {
    out.status = "invalid_start";
    out.reason = p;
    return out;
  }
  if (std::string p = runtime::goalPoseProblem(goal, veh); !p.empty()) {
    out.status = "invalid_goal";
    out.reason = p;
    return out;
  }
  out.lattice = planner.plan(grid, runtime::ContinuousState{start.x3, start.y3, start.theta3, start.alpha},
                             runtime::ContinuousState{goal.x3, goal.y3, goal.theta3, goal.alpha_e});
  out.status = runtime::toString(out.lattice.status);
  if (out.lattice.status != runtime::PlanStatus::kFound || !refiner) return out;
  if (out.lattice.motions.empty()) {
    out.refinement.status = RefineStatus::kFailed;
    out.refinement.reason = "start and goal share a lattice state: no lattice motion to refine";
    out.refinement.start = start;
    return out;
  }
  out.refinement = refiner->refine(grid, start, goal, out.lattice.motions, out.lattice.cost);
  if (out.refinement.status == RefineStatus::kRefined) return out;
  // The connection from the exact start (goal) to the nearest lattice state did not converge: try lattice
  // states a little ahead of and behind the vehicle (the goal) instead - first other starts with the
  // nearest goal, then other goals with the nearest start. The first refined one is returned; if none
  // refines, the nearest-state lattice plan and its failed refinement are kept.
  const int n = refiner->options().lattice_candidates;
  const auto deadline = runtime::detail::deadlineAfter(std::chrono::steady_clock::now(),
                                                       refiner->options().max_time_s - out.refinement.time_ms / 1000.0);
  const runtime::LatticeState s_near = out.lattice.motions.front().from, g_near = out.lattice.motions.back().to;
  std::vector<std::pair<runtime::LatticeState, runtime::LatticeState>> tries;
  for (const auto& c : candidatesNear(lib, s_near, start.x3, start.y3, start.theta3, n)) tries.emplace_back(c, g_near);
  for (const auto& c : candidatesNear(lib, g_near, goal.x3, goal.y3, goal.theta3, n / 2)) tries.emplace_back(s_near, c);
  int iterations = out.refinement.iterations;
  double time_ms = out.refinement.time_ms, cpu_ms = out.refinement.cpu_ms;
  for (const auto& [s, g] : tries) {
    if (pastDeadline(deadline, refiner->options().max_time_s, out.refinement)) break;
    runtime::PlanResult lp = planner.plan(grid, s, g);
    if (lp.status != runtime::PlanStatus::kFound || lp.motions.empty()) continue;
    RefineResult rr = refiner->refine(grid, start, goal, lp.motions, lp.cost, deadline);
    iterations += rr.iterations;
    time_ms += rr.time_ms;
    cpu_ms += rr.cpu_ms;
    if (rr.status != RefineStatus::kRefined) continue;
    out.lattice = std::move(lp);
    out.refinement = std::move(rr);
    break;
  }
  out.refinement.iterations = iterations;  // every refinement tried counts
  out.refinement.time_ms = time_ms;
  out.refinement.cpu_ms = cpu_ms;
  return out;
}

}  // namespace g2t::refine
