#include "g2t/runtime/library_validation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "g2t/model/vehicle.hpp"

namespace g2t::runtime {

namespace {

[[noreturn]] void fail(const std::string& msg) { throw std::invalid_argument("library: " + msg); }

std::string primName(std::size_t i, const schema::Primitive& p) {
  std::ostringstream os;
  os << "primitive " << i << " (heading " << p.start_heading << ", alpha " << p.start_alpha << " -> heading "
     << p.end_heading << ", alpha " << p.end_alpha << ", d = (" << p.dx << ", " << p.dy << "), "
     << (p.direction == schema::Direction::kForward ? "forward" : "backward") << ")";
  return os.str();
}

void validateLattice(const schema::LatticeInfo& l) {
  if (!(std::isfinite(l.resolution_m) && l.resolution_m > 0.0)) {
    fail("lattice resolution_m = " + std::to_string(l.resolution_m) + ": must be a positive length");
  }
  if (l.headingCount() == 0) fail("lattice has no headings");
  if (l.heading_angles.size() != l.heading_vectors.size()) {
    fail("lattice has " + std::to_string(l.heading_angles.size()) + " heading angles but " +
         std::to_string(l.heading_vectors.size()) + " heading vectors");
  }
  if (l.headingCount() > 32767) fail("lattice has too many headings");
  for (int k = 0; k < l.headingCount(); ++k) {
    const auto v = l.heading_vectors[k];
    if (v.x == 0 && v.y == 0) fail("heading " + std::to_string(k) + " has the zero vector");
    const double a = std::atan2(static_cast<double>(v.y), static_cast<double>(v.x));
    if (!(std::abs(std::remainder(a - l.heading_angles[k], 2 * M_PI)) < 1e-9)) {
      fail("heading " + std::to_string(k) + " angle " + std::to_string(l.heading_angles[k]) +
           " rad does not match its vector's atan2 " + std::to_string(a));
    }
  }
  if (l.alphaCount() == 0) fail("lattice has no alpha_e values");
  if (l.alphaCount() > 32767) fail("lattice has too many alpha_e values");
  if (l.beta3e.size() != l.alpha_e.size() || l.beta2e.size() != l.alpha_e.size()) {
    fail("lattice beta3e / beta2e sizes differ from alpha_e's " + std::to_string(l.alpha_e.size()));
  }
  for (int a = 0; a < l.alphaCount(); ++a) {
    if (!std::isfinite(l.alpha_e[a]) || !std::isfinite(l.beta3e[a]) || !std::isfinite(l.beta2e[a])) {
      fail("lattice alpha index " + std::to_string(a) + " has a non-finite alpha_e / beta3e / beta2e");
    }
    if (a > 0 && !(l.alpha_e[a] > l.alpha_e[a - 1])) {
      fail("lattice alpha_e[" + std::to_string(a) + "] = " + std::to_string(l.alpha_e[a]) + " rad is not ascending");
    }
  }
}

void checkClose(double got, double want, double tol, bool angle, const std::string& what, const std::string& who) {
  const double e = angle ? std::remainder(got - want, 2 * M_PI) : got - want;
  if (!(std::abs(e) <= tol)) {
    std::ostringstream os;
    os.precision(9);
    os << who << ": " << what << " = " << got << ", lattice value " << want << " (tolerance " << tol << ")";
    fail(os.str());
  }
}

void validatePrimitive(const schema::Library& lib, std::size_t i, const ValidationTolerances& tol) {
  const schema::Primitive& p = lib.primitives[i];
  const schema::LatticeInfo& l = lib.lattice;
  const std::string who = primName(i, p);
  if (p.start_heading < 0 || p.start_heading >= l.headingCount() || p.end_heading < 0 ||
      p.end_heading >= l.headingCount()) {
    fail(who + ": heading index out of range [0, " + std::to_string(l.headingCount()) + ")");
  }
  if (p.start_alpha < 0 || p.start_alpha >= l.alphaCount() || p.end_alpha < 0 || p.end_alpha >= l.alphaCount()) {
    fail(who + ": alpha index out of range [0, " + std::to_string(l.alphaCount()) + ")");
  }
  if (p.direction != schema::Direction::kForward && p.direction != schema::Direction::kBackward) {
    fail(who + ": direction " + std::to_string(static_cast<int>(p.direction)) + " is neither +1 nor -1");
  }
  if (std::abs(p.dx) > 32767 || std::abs(p.dy) > 32767) fail(who + ": displacement too large");
  const std::size_t n = p.t.size();
  if (n < 2) fail(who + ": has " + std::to_string(n) + " samples, needs at least 2");
  if (p.states.size() != 7 * n) {
    fail(who + ": states has " + std::to_string(p.states.size()) + " values, expected 7 x " + std::to_string(n));
  }
  if (!p.u.empty() && p.u.size() != n) {
    fail(who + ": u has " + std::to_string(p.u.size()) + " values, expected " + std::to_string(n));
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(p.t[k])) fail(who + ": t[" + std::to_string(k) + "] is not finite");
    if (k > 0 && p.t[k] < p.t[k - 1]) fail(who + ": t decreases at sample " + std::to_string(k));
    for (int j = 0; j < 7; ++j) {
      if (!std::isfinite(p.state(k, j))) {
        fail(who + ": state " + std::to_string(j) + " of sample " + std::to_string(k) + " is not finite");
      }
    }
  }
  for (double u : p.u) {
    if (!std::isfinite(u)) fail(who + ": u has a non-finite value");
  }
  const double r = l.resolution_m;
  // Start: origin, start heading, equilibrium of start alpha.
  checkClose(p.state(0, 0), 0.0, tol.position_m, false, "start x3", who);
  checkClose(p.state(0, 1), 0.0, tol.position_m, false, "start y3", who);
  checkClose(p.state(0, 2), l.heading_angles[p.start_heading], tol.angle_rad, true, "start theta3", who);
  checkClose(p.state(0, 3), l.beta3e[p.start_alpha], tol.angle_rad, false, "start beta3", who);
  checkClose(p.state(0, 4), l.beta2e[p.start_alpha], tol.angle_rad, false, "start beta2", who);
  checkClose(p.state(0, 5), l.alpha_e[p.start_alpha], tol.angle_rad, false, "start alpha", who);
  const std::size_t e = n - 1;
  checkClose(p.state(e, 0), p.dx * r, tol.position_m, false, "end x3", who);
  checkClose(p.state(e, 1), p.dy * r, tol.position_m, false, "end y3", who);
  checkClose(p.state(e, 2), l.heading_angles[p.end_heading], tol.angle_rad, true, "end theta3", who);
  checkClose(p.state(e, 3), l.beta3e[p.end_alpha], tol.angle_rad, false, "end beta3", who);
  checkClose(p.state(e, 4), l.beta2e[p.end_alpha], tol.angle_rad, false, "end beta2", who);
  checkClose(p.state(e, 5), l.alpha_e[p.end_alpha], tol.angle_rad, false, "end alpha", who);
  if (p.dx == 0 && p.dy == 0 && p.start_heading == p.end_heading && p.start_alpha == p.end_alpha) {
    fail(who + ": starts and ends in the same lattice state");
  }
  if (!(std::isfinite(p.length_m) && p.length_m >= 0.0)) {
    fail(who + ": length_m = " + std::to_string(p.length_m) + " must be a non-negative length");
  }
  const double displacement = std::hypot(p.dx * r, p.dy * r);
  if (p.length_m < displacement - tol.position_m) {
    fail(who + ": length_m = " + std::to_string(p.length_m) + " m is shorter than its displacement " +
         std::to_string(displacement) + " m");
  }
  const double factor = p.direction == schema::Direction::kBackward ? lib.cost.backward_factor : 1.0;
  const double want = p.length_m * factor;
  if (!(std::isfinite(p.cost) && p.cost > 0.0) || std::abs(p.cost - want) > tol.cost_rel * std::max(1.0, want)) {
    fail(who + ": cost = " + std::to_string(p.cost) + " differs from length_m x factor = " + std::to_string(want));
  }
}

}  // namespace

void validateLibrary(const schema::Library& lib, const ValidationTolerances& tol) {
  if (lib.schema_version != schema::kSchemaVersion) {
    fail("schema_version = " + std::to_string(lib.schema_version) + ", this runtime reads version " +
         std::to_string(schema::kSchemaVersion));
  }
  model::validate(lib.vehicle);
  validateLattice(lib.lattice);
  const auto& c = lib.cost;
  if (!(std::isfinite(c.backward_factor) && c.backward_factor > 0.0)) {
    fail("cost.backward_factor = " + std::to_string(c.backward_factor) + ": must be positive");
  }
  if (!(std::isfinite(c.direction_switch_cost) && c.direction_switch_cost >= 0.0)) {
    fail("cost.direction_switch_cost = " + std::to_string(c.direction_switch_cost) + " m: must be >= 0");
  }
  for (std::size_t i = 0; i < lib.primitives.size(); ++i) validatePrimitive(lib, i, tol);
}

}  // namespace g2t::runtime
