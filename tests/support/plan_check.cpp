// Independent plan checker; see plan_check.hpp for what is checked and why.
#include "plan_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace g2t::test_support {
namespace {

constexpr std::size_t kMaxFailuresPerCheck = 20;
// Layout of a stored sample (schema/library.hpp): x3, y3, theta3, beta3, beta2, alpha, omega.
enum : int { kX3 = 0, kY3 = 1, kTheta3 = 2, kBeta3 = 3, kBeta2 = 4, kAlpha = 5, kOmega = 6 };

/// Collects failures, at most kMaxFailuresPerCheck per check name (and counts the rest).
class Failures {
 public:
  explicit Failures(std::vector<std::string>& out) : out_(out) {}
  template <typename... Args>
  void add(const std::string& check, const Args&... parts) {
    std::size_t& n = counts_[check];
    ++n;
    if (n > kMaxFailuresPerCheck) return;
    std::ostringstream os;
    os.precision(9);
    os << check << ": ";
    (os << ... << parts);
    out_.push_back(os.str());
  }
  void finish() {
    for (const auto& [check, n] : counts_) {
      if (n > kMaxFailuresPerCheck) {
        out_.push_back(check + ": " + std::to_string(n - kMaxFailuresPerCheck) + " more failures not listed");
      }
    }
  }

 private:
  std::vector<std::string>& out_;
  std::map<std::string, std::size_t> counts_;
};

double angleDiff(double a, double b) { return std::abs(std::remainder(a - b, 2 * M_PI)); }

RigPose axpy(const RigPose& x, double h, const RigPose& d) {
  return {x.x3 + h * d.x3, x.y3 + h * d.y3, x.theta3 + h * d.theta3, x.beta3 + h * d.beta3, x.beta2 + h * d.beta2};
}

struct LatticeIndex {
  long x = 0, y = 0;
  int heading = 0, alpha = 0;
};

/// The lattice state an endpoint stands for; false with a reason if it is none.
bool latticeIndexOf(const schema::LatticeInfo& lat, const Endpoint& e, LatticeIndex& out, std::string& why) {
  const double r = lat.resolution_m;
  const double fx = e.x3 / r, fy = e.y3 / r;
  out.x = std::lround(fx);
  out.y = std::lround(fy);
  if (std::abs(fx - out.x) > 1e-9 || std::abs(fy - out.y) > 1e-9) {
    why = "position (" + std::to_string(e.x3) + ", " + std::to_string(e.y3) + ") m is not on the lattice grid";
    return false;
  }
  out.heading = -1;
  for (int k = 0; k < lat.headingCount(); ++k) {
    if (angleDiff(e.theta3, lat.heading_angles[k]) < 1e-9) out.heading = k;
  }
  out.alpha = -1;
  for (int a = 0; a < lat.alphaCount(); ++a) {
    if (std::abs(e.alpha_e - lat.alpha_e[a]) < 1e-9) out.alpha = a;
  }
  if (out.heading < 0 || out.alpha < 0) {
    why = "heading " + std::to_string(e.theta3) + " rad / alpha_e " + std::to_string(e.alpha_e) +
          " rad is not a lattice heading / equilibrium angle";
    return false;
  }
  return true;
}

RigPose latticePose(const schema::LatticeInfo& lat, long x, long y, int heading, int alpha) {
  return {x * lat.resolution_m, y * lat.resolution_m, lat.heading_angles[heading], lat.beta3e[alpha], lat.beta2e[alpha]};
}

double poseAngleError(const RigPose& a, const RigPose& b) {
  return std::max({angleDiff(a.theta3, b.theta3), std::abs(a.beta3 - b.beta3), std::abs(a.beta2 - b.beta2)});
}

/// Calls fn(ix, iy) for each cell whose closed square meets the convex polygon q; stops when fn returns false.
template <typename Fn>
bool touchedCells(const CheckGrid& grid, const std::array<std::array<double, 2>, 4>& q, const Fn& fn) {
  const double r = grid.resolution_m, ox = grid.origin_x_m, oy = grid.origin_y_m;
  double ymin = q[0][1], ymax = q[0][1];
  for (const auto& p : q) {
    ymin = std::min(ymin, p[1]);
    ymax = std::max(ymax, p[1]);
  }
  const long row_lo = static_cast<long>(std::ceil((ymin - oy) / r - 1.0));
  const long row_hi = static_cast<long>(std::floor((ymax - oy) / r));
  for (long iy = row_lo; iy <= row_hi; ++iy) {
    const double y0 = oy + iy * r, y1 = y0 + r;
    double xa = std::numeric_limits<double>::infinity(), xb = -xa;
    auto take = [&](double x) {
      xa = std::min(xa, x);
      xb = std::max(xb, x);
    };
    for (int i = 0; i < 4; ++i) {
      const auto& p = q[i];
      const auto& n = q[(i + 1) % 4];
      if (p[1] >= y0 && p[1] <= y1) take(p[0]);
      for (double yb : {y0, y1}) {
        if (p[1] != n[1] && std::min(p[1], n[1]) <= yb && yb <= std::max(p[1], n[1])) {
          take(p[0] + (yb - p[1]) / (n[1] - p[1]) * (n[0] - p[0]));
        }
      }
    }
    if (!(xa <= xb)) continue;  // the polygon misses this row's band
    const long col_lo = static_cast<long>(std::ceil((xa - ox) / r - 1.0));
    const long col_hi = static_cast<long>(std::floor((xb - ox) / r));
    for (long ix = col_lo; ix <= col_hi; ++ix) {
      if (!fn(ix, iy)) return false;
    }
  }
  return true;
}

std::array<std::array<double, 2>, 4> quad(const std::vector<std::array<double, 2>>& c, int body) {
  return {c[4 * body], c[4 * body + 1], c[4 * body + 2], c[4 * body + 3]};
}

/// One re-simulated configuration of the whole plan.
struct FinePoint {
  RigPose pose;
  double alpha = 0.0;
  double trailer_s = 0.0;     // accumulated trailer axle distance
  std::size_t primitive = 0;  // index in the plan
  double t = 0.0;             // time within the primitive, m of truck travel
};

}  // namespace

RigPose rigRate(const model::Geometry& g, const RigPose& p, double alpha, double v) {
  // Eq. (1a-e) of Ljungqvist et al. 2017, written out term by term.
  const double ta = std::tan(alpha), tb2 = std::tan(p.beta2);
  const double c2 = std::cos(p.beta2), s2 = std::sin(p.beta2), c3 = std::cos(p.beta3), s3 = std::sin(p.beta3);
  const double k = 1.0 + g.M1 / g.L1 * tb2 * ta;
  RigPose d;
  d.x3 = v * c3 * c2 * k * std::cos(p.theta3);
  d.y3 = v * c3 * c2 * k * std::sin(p.theta3);
  d.theta3 = v * s3 * c2 / g.L3 * k;
  d.beta3 = v * c2 * ((tb2 - g.M1 / g.L1 * ta) / g.L2 - s3 / g.L3 * k);
  d.beta2 = v * (ta / g.L1 - s2 / g.L2 + g.M1 / (g.L1 * g.L2) * c2 * ta);
  return d;
}

namespace {
/// u at time t by the library's documented profile (schema/README.md, "The steering profile between
/// samples"): the quadratic through the samples 2k, 2k + 1, 2k + 2 of the Hermite-Simpson interval that holds
/// stored interval i when the sample count is odd, else linear on [t_i, t_{i+1}].
double controlOn(const schema::Primitive& p, std::size_t i, double t) {
  const std::size_t n = p.t.size();
  if (n % 2 == 1 && n >= 3) {
    const std::size_t k = std::min(i - i % 2, n - 3);
    const double t0 = p.t[k], t1 = p.t[k + 1], t2 = p.t[k + 2];
    return p.u[k] * (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2)) + p.u[k + 1] * (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2)) +
           p.u[k + 2] * (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1));
  }
  const double f = (t - p.t[i]) / (p.t[i + 1] - p.t[i]);
  return p.u[i] + f * (p.u[i + 1] - p.u[i]);
}

/// alpha and omega at t on stored interval i: the stored sample i plus the integrals of u. The integrands
/// (u, and (t - s) u(s)) are polynomials of degree <= 3 in s, so Simpson's rule is exact.
void steeringOn(const schema::Primitive& p, std::size_t i, double t, double& alpha, double& omega) {
  const double t0 = p.t[i], h = t - t0;
  const double ua = controlOn(p, i, t0), um = controlOn(p, i, t0 + 0.5 * h), ub = controlOn(p, i, t);
  const double a0 = p.state(i, kAlpha), w0 = p.state(i, kOmega);
  omega = w0 + h / 6.0 * (ua + 4.0 * um + ub);
  alpha = a0 + w0 * h + h / 6.0 * (h * ua + 4.0 * (0.5 * h) * um);
}
}  // namespace

void steeringAt(const schema::Primitive& p, double t, double& alpha, double& omega) {
  if (p.t.size() < 2) throw std::invalid_argument("steeringAt: primitive has fewer than 2 samples");
  const auto it = std::upper_bound(p.t.begin(), p.t.end(), t);
  std::size_t i = it == p.t.begin() ? 0 : static_cast<std::size_t>(it - p.t.begin()) - 1;
  i = std::min(i, p.t.size() - 2);
  steeringOn(p, i, t, alpha, omega);
}

RigPose resimulate(const model::Geometry& g, const schema::Primitive& p, const RigPose& from, double max_step_m,
                   bool reversed, const std::function<void(double, const RigPose&, double)>& observer,
                   const std::function<void(std::size_t, const RigPose&)>& at_sample) {
  const std::size_t n = p.samples();
  if (n < 2) throw std::invalid_argument("resimulate: primitive has fewer than 2 samples");
  // Time runs forward (sgn = +1) or backward from the end (sgn = -1); d pose / d tau = sgn v f(pose, alpha).
  const double v = (p.direction == schema::Direction::kForward ? 1.0 : -1.0) * (reversed ? -1.0 : 1.0);
  RigPose x = from;
  observer(reversed ? p.t[n - 1] : p.t[0], x, p.state(reversed ? n - 1 : 0, kAlpha));
  for (std::size_t m = 0; m + 1 < n; ++m) {
    const std::size_t i = reversed ? n - 2 - m : m;  // stored interval [t_i, t_{i+1}]
    const std::size_t to = reversed ? i : i + 1;     // the sample this interval's integration reaches
    const double dt = p.t[i + 1] - p.t[i];
    if (!(dt > 0.0)) throw std::invalid_argument("resimulate: stored sample times are not increasing");
    const int steps = std::max(1, static_cast<int>(std::ceil(dt / max_step_m)));
    const double h = dt / steps;
    auto alphaAt = [&](double t) {
      double a, w;
      steeringOn(p, i, t, a, w);
      return a;
    };
    const double t_begin = reversed ? p.t[i + 1] : p.t[i], dir = reversed ? -1.0 : 1.0;
    for (int j = 0; j < steps; ++j) {
      const double t = t_begin + dir * j * h;
      const bool last = j + 1 == steps;
      const double tn = last ? p.t[to] : t + dir * h;
      const double am = alphaAt(t + dir * 0.5 * h), an = last ? p.state(to, kAlpha) : alphaAt(tn);
      const RigPose k1 = rigRate(g, x, alphaAt(t), v);
      const RigPose k2 = rigRate(g, axpy(x, 0.5 * h, k1), am, v);
      const RigPose k3 = rigRate(g, axpy(x, 0.5 * h, k2), am, v);
      const RigPose k4 = rigRate(g, axpy(x, h, k3), an, v);
      x.x3 += h / 6 * (k1.x3 + 2 * k2.x3 + 2 * k3.x3 + k4.x3);
      x.y3 += h / 6 * (k1.y3 + 2 * k2.y3 + 2 * k3.y3 + k4.y3);
      x.theta3 += h / 6 * (k1.theta3 + 2 * k2.theta3 + 2 * k3.theta3 + k4.theta3);
      x.beta3 += h / 6 * (k1.beta3 + 2 * k2.beta3 + 2 * k3.beta3 + k4.beta3);
      x.beta2 += h / 6 * (k1.beta2 + 2 * k2.beta2 + 2 * k3.beta2 + k4.beta2);
      observer(tn, x, an);
    }
    at_sample(to, x);
  }
  return x;
}

std::vector<std::array<double, 2>> bodyCorners(const model::VehicleParams& v, const RigPose& p, double grow_m) {
  const model::Geometry& g = v.geometry;
  const double th3 = p.theta3, th2 = th3 + p.beta3, th1 = th2 + p.beta2;
  // Axles along the chain trailer -> dolly -> hitch -> truck rear axle (Fig. 1).
  const double dx = p.x3 + g.L3 * std::cos(th3), dy = p.y3 + g.L3 * std::sin(th3);
  const double hx = dx + g.L2 * std::cos(th2), hy = dy + g.L2 * std::sin(th2);
  const double tx = hx + g.M1 * std::cos(th1), ty = hy + g.M1 * std::sin(th1);
  std::vector<std::array<double, 2>> out;
  out.reserve(12);
  auto rect = [&](const model::BodyRect& b, double ox, double oy, double th) {
    const double c = std::cos(th), s = std::sin(th);
    const double x0 = b.x_min - grow_m, x1 = b.x_max + grow_m, w = 0.5 * b.width + grow_m;
    for (const auto& [bx, by] : {std::pair{x0, -w}, std::pair{x1, -w}, std::pair{x1, w}, std::pair{x0, w}}) {
      out.push_back({ox + c * bx - s * by, oy + s * bx + c * by});
    }
  };
  rect(v.footprint.trailer, p.x3, p.y3, th3);
  rect(v.footprint.dolly, dx, dy, th2);
  rect(v.footprint.truck, tx, ty, th1);
  return out;
}

void forEachTouchedCell(const CheckGrid& grid, const std::array<std::array<double, 2>, 4>& q,
                        const std::function<void(long, long)>& cell) {
  touchedCells(grid, q, [&](long ix, long iy) {
    cell(ix, iy);
    return true;
  });
}

bool rectanglesFree(const CheckGrid& grid, const std::vector<std::array<double, 2>>& corners) {
  for (int b = 0; b < static_cast<int>(corners.size() / 4); ++b) {
    if (!touchedCells(grid, quad(corners, b), [&](long ix, long iy) { return !grid.blocked(ix, iy); })) return false;
  }
  return true;
}

PlanCheckReport checkPlan(const schema::Library& lib, const CheckGrid& grid, const PlanUnderTest& plan,
                          const PlanCheckOptions& opt) {
  PlanCheckReport rep;
  Failures fail(rep.failures);
  const schema::LatticeInfo& lat = lib.lattice;
  const model::Geometry& g = lib.vehicle.geometry;
  const model::Limits& lim = lib.vehicle.limits;
  const double r = lat.resolution_m;

  // ---- 1. chain ----
  LatticeIndex s0, sg;
  std::string why;
  if (!latticeIndexOf(lat, plan.start, s0, why)) fail.add("start", why);
  if (!latticeIndexOf(lat, plan.goal, sg, why)) fail.add("goal", why);
  if (plan.primitives.empty()) fail.add("chain", "the plan has no primitives");
  if (plan.directions.size() != plan.primitives.size()) fail.add("chain", "directions and primitives differ in number");
  if (!rep.failures.empty()) {
    fail.finish();
    return rep;
  }
  LatticeIndex at = s0;
  double cost = 0.0;
  for (std::size_t k = 0; k < plan.primitives.size(); ++k) {
    const int32_t id = plan.primitives[k];
    if (id < 0 || static_cast<std::size_t>(id) >= lib.primitives.size()) {
      fail.add("chain", "primitive ", k, " has id ", id, ", not in the library");
      fail.finish();
      return rep;
    }
    const schema::Primitive& p = lib.primitives[id];
    const int dir = p.direction == schema::Direction::kForward ? 1 : -1;
    if (p.reduced_away) fail.add("chain", "primitive ", k, " (id ", id, ") was reduced away");
    if (dir != plan.directions[k]) fail.add("chain", "primitive ", k, " (id ", id, ") reported direction ", plan.directions[k], ", is ", dir);
    if (p.start_heading != at.heading || p.start_alpha != at.alpha) {
      fail.add("chain", "primitive ", k, " (id ", id, ") starts at (heading ", p.start_heading, ", alpha ", p.start_alpha,
               "), the plan is at (", at.heading, ", ", at.alpha, ")");
    }
    if (p.samples() < 2 || p.states.size() != 7 * p.samples() || p.u.size() != p.samples()) {
      fail.add("chain", "primitive ", k, " (id ", id, ") has an inconsistent trajectory");
      fail.finish();
      return rep;
    }
    at = {at.x + p.dx, at.y + p.dy, p.end_heading, p.end_alpha};
    cost += p.cost;
    if (k > 0 && plan.directions[k] != plan.directions[k - 1]) cost += lib.cost.direction_switch_cost;
  }
  if (at.x != sg.x || at.y != sg.y || at.heading != sg.heading || at.alpha != sg.alpha) {
    fail.add("chain", "the primitives end at (", at.x, ", ", at.y, ", heading ", at.heading, ", alpha ", at.alpha,
             "), the goal is (", sg.x, ", ", sg.y, ", ", sg.heading, ", ", sg.alpha, ")");
  }
  if (!(std::abs(cost - plan.cost) <= 1e-9 * (1.0 + std::abs(cost)))) {
    fail.add("cost", "reported ", plan.cost, " m, primitives and switches add up to ", cost, " m");
  }

  // ---- 2-4. re-simulation, bounds, footprint ----
  auto checkEquilibrium = [&](const LatticeIndex& s, const char* where) {
    const RigPose d = rigRate(g, latticePose(lat, s.x, s.y, s.heading, s.alpha), lat.alpha_e[s.alpha], 1.0);
    if (std::abs(d.beta3) > opt.equilibrium_rate_tol || std::abs(d.beta2) > opt.equilibrium_rate_tol) {
      fail.add("equilibrium", where, ": alpha_e ", lat.alpha_e[s.alpha], " with beta3e ", lat.beta3e[s.alpha], ", beta2e ",
               lat.beta2e[s.alpha], " is not an equilibrium of eq. (1): d beta3/dt ", d.beta3, ", d beta2/dt ", d.beta2);
    }
  };
  checkEquilibrium(s0, "start");

  // Re-simulation by runs of one direction: forward runs from their first joint in driving time, backward
  // runs from their last joint in reversed time (their stable direction, Theorem 1), never reset inside a run.
  const std::size_t n = plan.primitives.size();
  std::vector<LatticeIndex> joints{s0};
  for (std::size_t k = 0; k < n; ++k) {
    const schema::Primitive& p = lib.primitives[plan.primitives[k]];
    joints.push_back({joints.back().x + p.dx, joints.back().y + p.dy, p.end_heading, p.end_alpha});
    checkEquilibrium(joints.back(), "joint");
  }
  std::vector<std::vector<FinePoint>> per(n);
  // m: the primitive's place in its run (1 = integrated from a lattice joint); the tolerances scale with it.
  auto resimulateOne = [&](std::size_t k, const RigPose& from, bool reversed, std::size_t m) {
    const double tol_scale = static_cast<double>(m);
    const schema::Primitive& p = lib.primitives[plan.primitives[k]];
    const double ox = joints[k].x * r, oy = joints[k].y * r;
    const RigPose end = resimulate(
        g, p, from, opt.max_integration_step_m, reversed,
        [&](double t, const RigPose& pose, double alpha) { per[k].push_back({pose, alpha, 0.0, k, t}); },
        [&](std::size_t i, const RigPose& pose) {
          const RigPose stored{ox + p.state(i, kX3), oy + p.state(i, kY3), p.state(i, kTheta3), p.state(i, kBeta3),
                               p.state(i, kBeta2)};
          const double ep = std::hypot(pose.x3 - stored.x3, pose.y3 - stored.y3), ea = poseAngleError(pose, stored);
          rep.max_sample_position_error_m = std::max(rep.max_sample_position_error_m, ep);
          rep.max_sample_angle_error_rad = std::max(rep.max_sample_angle_error_rad, ea);
          if (ep > tol_scale * opt.sample_position_tol_m || ea > tol_scale * opt.sample_angle_tol_rad) {
            fail.add("resimulation", "primitive ", k, " (id ", plan.primitives[k], ") sample ", i, ": ", ep, " m / ", ea,
                     " rad from the stored state");
          }
        });
    if (reversed) std::reverse(per[k].begin(), per[k].end());
    rep.integration_steps += per[k].size() - 1;
    rep.truck_travel_m += p.T;
    const LatticeIndex& target_index = joints[reversed ? k : k + 1];
    const RigPose target = latticePose(lat, target_index.x, target_index.y, target_index.heading, target_index.alpha);
    const double ep = std::hypot(end.x3 - target.x3, end.y3 - target.y3), ea = poseAngleError(end, target);
    rep.max_joint_position_error_m = std::max(rep.max_joint_position_error_m, ep);
    rep.max_joint_angle_error_rad = std::max(rep.max_joint_angle_error_rad, ea);
    if (ep > tol_scale * opt.joint_position_tol_m || ea > tol_scale * opt.joint_angle_tol_rad) {
      fail.add("joint", "primitive ", k, " (id ", plan.primitives[k], ", ", reversed ? "backward, re-simulated from its end" : "forward",
               "): the re-simulated rig reaches its ", reversed ? "start" : "end", " joint ", ep, " m / ", ea,
               " rad from the lattice state");
    }
    for (std::size_t i : {std::size_t{0}, p.samples() - 1}) {
      const double alpha_e = lat.alpha_e[joints[i == 0 ? k : k + 1].alpha];
      if (std::abs(p.state(i, kAlpha) - alpha_e) > opt.bound_slack) {
        fail.add("joint", "primitive ", k, " (id ", plan.primitives[k], ") sample ", i, " has alpha ", p.state(i, kAlpha),
                 ", its joint's alpha_e is ", alpha_e);
      }
      if (std::abs(p.state(i, kOmega)) > opt.bound_slack) {
        fail.add("bounds", "omega = ", p.state(i, kOmega), " at an end of primitive ", k);
      }
    }
    for (std::size_t i = 0; i < p.samples(); ++i) {
      const double w = p.state(i, kOmega);
      if (std::abs(w) > lim.omega_max + opt.bound_slack) fail.add("bounds", "|omega| = ", std::abs(w), " at primitive ", k, " sample ", i);
      if (std::abs(p.u[i]) > lim.u_max + opt.bound_slack) fail.add("bounds", "|u| = ", std::abs(p.u[i]), " at primitive ", k, " sample ", i);
    }
    return end;
  };
  for (std::size_t k = 0; k < n;) {
    std::size_t e = k;
    const bool forward = lib.primitives[plan.primitives[k]].direction == schema::Direction::kForward;
    while (e + 1 < n && (lib.primitives[plan.primitives[e + 1]].direction == schema::Direction::kForward) == forward) ++e;
    if (forward) {
      RigPose x = latticePose(lat, joints[k].x, joints[k].y, joints[k].heading, joints[k].alpha);
      for (std::size_t q = k; q <= e; ++q) x = resimulateOne(q, x, false, q - k + 1);
    } else {
      RigPose x = latticePose(lat, joints[e + 1].x, joints[e + 1].y, joints[e + 1].heading, joints[e + 1].alpha);
      for (std::size_t q = e + 1; q-- > k;) x = resimulateOne(q, x, true, e + 1 - q);
    }
    k = e + 1;
  }
  std::vector<FinePoint> fine;
  for (auto& v : per) fine.insert(fine.end(), v.begin(), v.end());

  // Lengths, bounds and the footprint along the re-simulated motion, in driving order.
  std::vector<double> length(n, 0.0);
  const double delta = opt.max_point_step_m;
  std::vector<std::array<double, 2>> prev_corners;
  bool prev_checked = false;
  double travel_since_check = 0.0;
  auto checkFootprint = [&](const FinePoint& f) {
    ++rep.footprint_poses;
    if (!rectanglesFree(grid, bodyCorners(lib.vehicle, f.pose, 0.5 * delta))) {
      fail.add("footprint", "primitive ", f.primitive, " (id ", plan.primitives[f.primitive], ") at t = ", f.t,
               " m: the rig at (", f.pose.x3, ", ", f.pose.y3, ", theta3 ", f.pose.theta3,
               ") touches an occupied or off-map cell");
    }
  };
  for (std::size_t i = 0; i < fine.size(); ++i) {
    FinePoint& f = fine[i];
    const std::vector<std::array<double, 2>> corners = bodyCorners(lib.vehicle, f.pose, 0.0);
    if (i == 0) {
      checkFootprint(f);
      prev_checked = true;
    } else {
      const FinePoint& b = fine[i - 1];
      const double ds = std::hypot(f.pose.x3 - b.pose.x3, f.pose.y3 - b.pose.y3);
      f.trailer_s = b.trailer_s + ds;
      if (f.primitive == b.primitive) length[f.primitive] += ds;
      double step = 0.0;  // the largest displacement of a body point: a corner's, for rigid rectangles
      for (std::size_t c = 0; c < corners.size(); ++c) {
        step = std::max(step, std::hypot(corners[c][0] - prev_corners[c][0], corners[c][1] - prev_corners[c][1]));
      }
      if (step > delta) fail.add("footprint", "one integration step moves a body point ", step, " m > ", delta, " m");
      if (travel_since_check + step > delta) {  // check the previous configuration: the travel since stays <= delta
        if (!prev_checked) checkFootprint(b);
        travel_since_check = step;
      } else {
        travel_since_check += step;
      }
      prev_checked = false;
    }
    prev_corners = corners;
    if (std::abs(f.pose.beta3) > lim.beta3_max + opt.bound_slack) fail.add("bounds", "|beta3| = ", std::abs(f.pose.beta3), " at primitive ", f.primitive);
    if (std::abs(f.pose.beta2) > lim.beta2_max + opt.bound_slack) fail.add("bounds", "|beta2| = ", std::abs(f.pose.beta2), " at primitive ", f.primitive);
    if (std::abs(f.alpha) > lim.alphaBound() + opt.bound_slack) fail.add("bounds", "|alpha| = ", std::abs(f.alpha), " at primitive ", f.primitive);
  }
  if (!prev_checked) checkFootprint(fine.back());
  for (std::size_t k = 0; k < n; ++k) {
    const schema::Primitive& p = lib.primitives[plan.primitives[k]];
    if (std::abs(length[k] - p.length_m) > opt.length_rel_tol * std::max(1.0, p.length_m)) {
      fail.add("length", "primitive ", k, " (id ", plan.primitives[k], ") stores length ", p.length_m,
               " m, re-simulated trailer path ", length[k], " m");
    }
  }

  // ---- 5. path ----
  const std::vector<PathPoint>& path = plan.path;
  if (!path.empty()) {
    auto poseOf = [](const PathPoint& q) { return RigPose{q.x3, q.y3, q.theta3, q.beta3, q.beta2}; };
    const RigPose start = latticePose(lat, s0.x, s0.y, s0.heading, s0.alpha);
    const RigPose goal = latticePose(lat, sg.x, sg.y, sg.heading, sg.alpha);
    for (const auto& [q, target, name] : {std::tuple{path.front(), start, "first"}, std::tuple{path.back(), goal, "last"}}) {
      const RigPose pq = poseOf(q);
      if (std::hypot(pq.x3 - target.x3, pq.y3 - target.y3) > 1e-6 || poseAngleError(pq, target) > 1e-6) {
        fail.add("path", "the ", name, " sample (", q.x3, ", ", q.y3, ", ", q.theta3, ") is not the plan's endpoint");
      }
    }
    if (std::abs(path.front().s) > 1e-12) fail.add("path", "s starts at ", path.front().s);
    std::vector<int> runs_path, runs_prim;
    for (const auto& q : path) {
      if (runs_path.empty() || runs_path.back() != q.direction) runs_path.push_back(q.direction);
    }
    for (int d : plan.directions) {
      if (runs_prim.empty() || runs_prim.back() != d) runs_prim.push_back(d);
    }
    if (runs_path != runs_prim) fail.add("path", "the samples' directions do not follow the primitives' (", runs_path.size(), " vs ", runs_prim.size(), " runs)");
    std::size_t j = 0;
    for (std::size_t i = 0; i < path.size(); ++i) {
      const PathPoint& q = path[i];
      if (i > 0) {
        const double d = std::hypot(q.x3 - path[i - 1].x3, q.y3 - path[i - 1].y3);
        if (d > opt.path_spacing_m + 1e-9) fail.add("path", "samples ", i - 1, " and ", i, " are ", d, " m apart");
        if (std::abs(q.s - path[i - 1].s - d) > 1e-9 * (1.0 + q.s)) fail.add("path", "s at sample ", i, " is not the accumulated distance");
      }
      // The nearest re-simulated configuration of the sample's direction within 1 m of trailer travel ahead
      // of the last match; "nearest" in position plus 1 m per radian of (theta3, beta3, beta2, alpha), so
      // that a backward primitive retracing the forward one before a cusp is told apart from it.
      const double horizon = fine[j].trailer_s + 1.0;
      std::size_t best = j;
      double best_m = std::numeric_limits<double>::infinity(), best_d = best_m, ea = best_m, es = best_m;
      for (std::size_t f = j; f < fine.size() && fine[f].trailer_s <= horizon; ++f) {
        if (plan.directions[fine[f].primitive] != q.direction) continue;
        const double d = std::hypot(q.x3 - fine[f].pose.x3, q.y3 - fine[f].pose.y3);
        const double a = poseAngleError(poseOf(q), fine[f].pose), s = std::abs(q.alpha - fine[f].alpha);
        if (d + a + s < best_m) {
          best_m = d + a + s;
          best_d = d;
          ea = a;
          es = s;
          best = f;
        }
      }
      j = best;
      rep.max_path_steering_error_rad = std::max(rep.max_path_steering_error_rad, es);
      if (es > opt.path_steering_tol_rad) {
        fail.add("path", "sample ", i, " (", q.x3, ", ", q.y3, ") has alpha ", q.alpha, ", the profile ", q.alpha - es,
                 " or ", q.alpha + es);
      }
      rep.max_path_position_error_m = std::max(rep.max_path_position_error_m, best_d);
      rep.max_path_angle_error_rad = std::max(rep.max_path_angle_error_rad, ea);
      if (best_d > opt.path_position_tol_m || ea > opt.path_angle_tol_rad) {
        fail.add("path", "sample ", i, " (", q.x3, ", ", q.y3, ") is ", best_d, " m / ", ea, " rad from the re-simulated motion");
      }
    }
    if (j + 1 < fine.size() && fine.back().trailer_s - fine[j].trailer_s > opt.path_spacing_m + 1e-6) {
      fail.add("path", "the path stops ", fine.back().trailer_s - fine[j].trailer_s, " m of trailer travel before the motion ends");
    }
  }
  fail.finish();
  return rep;
}

std::string PlanCheckReport::summary() const {
  std::ostringstream os;
  os.precision(3);
  os << (ok() ? "ok" : "FAILED") << ": re-simulated " << truck_travel_m << " m (" << integration_steps
     << " RK4 steps), worst sample error " << max_sample_position_error_m << " m / " << max_sample_angle_error_rad
     << " rad, joints " << max_joint_position_error_m << " m / " << max_joint_angle_error_rad << " rad, path "
     << max_path_position_error_m << " m / " << max_path_angle_error_rad << " rad, steering "
     << max_path_steering_error_rad << " rad; " << footprint_poses
     << " footprint poses";
  for (const auto& f : failures) os << "\n  " << f;
  return os.str();
}

PlanUnderTest planFromJson(const std::string& json_text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("plan file is not JSON: ") + e.what());
  }
  auto need = [](const nlohmann::json& o, const char* key) -> const nlohmann::json& {
    if (!o.is_object() || !o.contains(key)) throw std::runtime_error(std::string("plan file: missing key '") + key + "'");
    return o.at(key);
  };
  if (need(j, "format") != "g2t-plan" || need(j, "format_version") != 1) {
    throw std::runtime_error("plan file: not a g2t-plan version 1 file");
  }
  if (need(j, "status") != "success" && need(j, "status") != "found") {  // plan_format.md says "success"; lattice-plan wrote "found"
    throw std::runtime_error("plan file: status is " + need(j, "status").dump() + ", not \"success\"");
  }
  PlanUnderTest p;
  auto endpoint = [&](const nlohmann::json& e) {
    return Endpoint{need(e, "x").get<double>(), need(e, "y").get<double>(), need(e, "heading").get<double>(),
                    need(e, "steering").get<double>()};
  };
  p.start = endpoint(need(j, "start"));
  p.goal = endpoint(need(j, "goal"));
  p.cost = need(j, "cost").get<double>();
  for (const auto& e : need(j, "primitives")) {
    p.primitives.push_back(need(e, "id").get<int32_t>());
    p.directions.push_back(need(e, "direction").get<int>());
  }
  for (const auto& e : need(j, "path")) {
    p.path.push_back({need(e, "x3").get<double>(), need(e, "y3").get<double>(), need(e, "theta3").get<double>(),
                      need(e, "beta3").get<double>(), need(e, "beta2").get<double>(), need(e, "alpha").get<double>(),
                      need(e, "direction").get<int>(), need(e, "s").get<double>()});
  }
  return p;
}

}  // namespace g2t::test_support
