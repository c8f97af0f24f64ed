// The consistency rules of a Library (see validate.hpp). Object paths name where the value is stored.
#include "g2t/schema/validate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bound_table.hpp"
#include "footprint_table.hpp"
#include "g2t/model/vehicle.hpp"

namespace g2t::schema {
namespace {

constexpr double kAngleTol = 1e-9;   // heading_angles vs atan2(heading_vectors), rad
constexpr double kOriginTol = 1e-6;  // trajectory start at the origin / start heading, m and rad
constexpr int32_t kMaxRadius = 4096;
constexpr double kMaxResolution = 100.0;  // m: a lattice coarser than a football pitch is a unit error
constexpr int kMaxIndex = 32767;          // headings, alpha values, |dx|, |dy|: the planner's int16/int32 packing

class Checker {
 public:
  explicit Checker(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& object, const std::string& problem) const {
    throw FormatError(file_, object, problem);
  }
  static std::string at(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }
  static std::string num(double v) {
    std::ostringstream os;
    os.precision(17);
    os << v;
    return os.str();
  }
  void index(const std::string& obj, int64_t v, int64_t lo, int64_t n, const std::string& what) const {
    if (v < lo || v >= n) {
      fail(obj, "value " + std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(n) +
                    ") (" + what + ")");
    }
  }
  void finite(const std::string& obj, double v) const {
    if (!std::isfinite(v)) fail(obj, "value " + num(v) + " is not finite");
  }
  void finiteNonNegative(const std::string& obj, double v) const {
    finite(obj, v);
    if (v < 0) fail(obj, "value " + num(v) + " is negative");
  }

 private:
  const std::string& file_;
};

void checkLattice(const Checker& c, const LatticeInfo& l) {
  if (!(std::isfinite(l.resolution_m) && l.resolution_m > 0)) {
    c.fail("/lattice@resolution_m", "value " + Checker::num(l.resolution_m) + " must be a positive length");
  }
  const std::size_t H = l.heading_vectors.size(), A = l.alpha_e.size();
  if (H == 0) c.fail("/lattice/heading_vectors", "no headings");
  if (l.heading_angles.size() != H) {
    c.fail("/lattice/heading_angles", std::to_string(l.heading_angles.size()) + " angles for " + std::to_string(H) +
                                          " heading vectors");
  }
  for (std::size_t k = 0; k < H; ++k) {
    const model::GridVec v = l.heading_vectors[k];
    if (v.x == 0 && v.y == 0) c.fail(Checker::at("/lattice/heading_vectors", k), "zero vector");
    const double want = std::atan2(static_cast<double>(v.y), static_cast<double>(v.x));
    const std::string obj = Checker::at("/lattice/heading_angles", k);
    c.finite(obj, l.heading_angles[k]);
    if (std::abs(std::remainder(l.heading_angles[k] - want, 2 * M_PI)) > kAngleTol) {
      c.fail(obj, "angle " + Checker::num(l.heading_angles[k]) + " rad is not atan2 of heading vector (" +
                      std::to_string(v.x) + ", " + std::to_string(v.y) + ") = " + Checker::num(want));
    }
  }
  if (A == 0) c.fail("/lattice/alpha_e", "no equilibrium steering angles");
  if (l.beta3e.size() != A) c.fail("/lattice/beta3e", std::to_string(l.beta3e.size()) + " values for " + std::to_string(A) + " alpha_e");
  if (l.beta2e.size() != A) c.fail("/lattice/beta2e", std::to_string(l.beta2e.size()) + " values for " + std::to_string(A) + " alpha_e");
  for (std::size_t a = 0; a < A; ++a) {
    c.finite(Checker::at("/lattice/alpha_e", a), l.alpha_e[a]);
    c.finite(Checker::at("/lattice/beta3e", a), l.beta3e[a]);
    c.finite(Checker::at("/lattice/beta2e", a), l.beta2e[a]);
    if (a > 0 && !(l.alpha_e[a] > l.alpha_e[a - 1])) c.fail(Checker::at("/lattice/alpha_e", a), "not strictly ascending");
  }
}

/// validateForPlanning's lattice rules (on top of checkLattice's).
void checkPlanningLattice(const Checker& c, const LatticeInfo& l) {
  const std::size_t H = l.heading_vectors.size(), A = l.alpha_e.size();
  if (!(l.resolution_m <= kMaxResolution)) {
    c.fail("/lattice@resolution_m", "value " + Checker::num(l.resolution_m) + " must be a length in (0, " +
                                        Checker::num(kMaxResolution) + "] m");
  }
  if (H > kMaxIndex) c.fail("/lattice/heading_vectors", std::to_string(H) + " headings, more than " + std::to_string(kMaxIndex));
  if (A > kMaxIndex) c.fail("/lattice/alpha_e", std::to_string(A) + " values, more than " + std::to_string(kMaxIndex));
  // The grid's reflections map alpha_e to -alpha_e (planner symmetry, heuristic table slabs).
  for (std::size_t a = 0; a < A; ++a) {
    if (std::abs(l.alpha_e[a] + l.alpha_e[A - 1 - a]) > kAngleTol) {
      c.fail(Checker::at("/lattice/alpha_e", a), "value " + Checker::num(l.alpha_e[a]) +
                                                     " rad has no mirror value: alpha_e must be symmetric about 0");
    }
  }
}

void checkClose(const Checker& c, const std::string& obj, const char* what, double got, double want, bool angle, double tol) {
  const double e = angle ? std::remainder(got - want, 2 * M_PI) : got - want;
  if (!(std::abs(e) <= tol)) {
    c.fail(obj, std::string(what) + " = " + Checker::num(got) + ", its lattice state has " + Checker::num(want) +
                    " (tolerance " + Checker::num(tol) + ")");
  }
}

void checkEndSamples(const Checker& c, const Library& lib, const Primitive& p, std::size_t i, std::size_t base,
                     const PlanningTolerances& tol) {
  const LatticeInfo& l = lib.lattice;
  const std::size_t n = p.t.size();
  const std::string prim = " (primitive " + std::to_string(i) + ")";
  const std::string first = "/primitives/traj_states[" + std::to_string(base) + "]" + prim;
  const std::string last = "/primitives/traj_states[" + std::to_string(base + n - 1) + "]" + prim;
  const auto sa = static_cast<std::size_t>(p.start_alpha), ea = static_cast<std::size_t>(p.end_alpha);
  checkClose(c, first, "beta3", p.state(0, 3), l.beta3e[sa], false, tol.angle_rad);
  checkClose(c, first, "beta2", p.state(0, 4), l.beta2e[sa], false, tol.angle_rad);
  checkClose(c, first, "alpha", p.state(0, 5), l.alpha_e[sa], false, tol.angle_rad);
  const double r = l.resolution_m;
  checkClose(c, last, "x3", p.state(n - 1, 0), p.dx * r, false, tol.position_m);
  checkClose(c, last, "y3", p.state(n - 1, 1), p.dy * r, false, tol.position_m);
  checkClose(c, last, "theta3", p.state(n - 1, 2), l.heading_angles[static_cast<std::size_t>(p.end_heading)], true, tol.angle_rad);
  checkClose(c, last, "beta3", p.state(n - 1, 3), l.beta3e[ea], false, tol.angle_rad);
  checkClose(c, last, "beta2", p.state(n - 1, 4), l.beta2e[ea], false, tol.angle_rad);
  checkClose(c, last, "alpha", p.state(n - 1, 5), l.alpha_e[ea], false, tol.angle_rad);
}

void checkRecord(const Checker& c, const Library& lib, const Primitive& p, std::size_t i, const PlanningTolerances& tol) {
  const double r = lib.lattice.resolution_m;
  if (p.dx == 0 && p.dy == 0 && p.start_heading == p.end_heading && p.start_alpha == p.end_alpha) {
    c.fail(Checker::at("/primitives/dx", i), "the primitive starts and ends in the same lattice state");
  }
  const double displacement = std::hypot(p.dx * r, p.dy * r);
  if (p.length_m < displacement - tol.position_m) {
    c.fail(Checker::at("/primitives/length_m", i), "value " + Checker::num(p.length_m) +
                                                       " m is shorter than the displacement " + Checker::num(displacement) + " m");
  }
  const double want = p.length_m * (p.direction == Direction::kBackward ? lib.cost.backward_factor : 1.0);
  if (!(p.cost > 0.0) || std::abs(p.cost - want) > tol.cost_rel * std::max(1.0, want)) {
    c.fail(Checker::at("/primitives/cost", i), "value " + Checker::num(p.cost) + " is not length_m x factor = " + Checker::num(want));
  }
}

/// The first and last samples are the start and end lattice states (`n` samples, held in `p` when
/// `samples`); length and cost agree.
void checkEnds(const Checker& c, const Library& lib, const Primitive& p, std::size_t i, std::size_t base,
               const PlanningTolerances& tol, std::size_t n, bool samples) {
  const std::string prim = " (primitive " + std::to_string(i) + ")";
  if (n < 2) c.fail("/primitives/traj_offset" + prim, std::to_string(n) + " samples: a trajectory needs at least 2");
  if (samples) checkEndSamples(c, lib, p, i, base, tol);
  checkRecord(c, lib, p, i, tol);
}

void checkTrajectory(const Checker& c, const Library& lib, const Primitive& p, std::size_t i, std::size_t base) {
  const std::size_t n = p.t.size();
  const std::string prim = " (primitive " + std::to_string(i) + ")";
  if (p.states.size() != 7 * n) {
    c.fail("/primitives/traj_states" + prim,
           std::to_string(p.states.size()) + " state values for " + std::to_string(n) + " samples (need 7 each)");
  }
  if (p.u.size() != n) {
    c.fail("/primitives/traj_u" + prim, std::to_string(p.u.size()) + " controls for " + std::to_string(n) + " samples");
  }
  // Paths are only built on failure: this loop runs over every sample of the library.
  auto row = [&](const char* ds, std::size_t s) { return "/primitives/" + std::string(ds) + "[" + std::to_string(base + s) + "]"; };
  for (std::size_t s = 0; s < n; ++s) {
    if (!std::isfinite(p.t[s])) c.finite(row("traj_t", s) + prim, p.t[s]);
    if (!std::isfinite(p.u[s])) c.finite(row("traj_u", s) + prim, p.u[s]);
    for (int k = 0; k < 7; ++k) {
      if (!std::isfinite(p.state(s, k))) {
        c.finite(row("traj_states", s) + "[" + std::to_string(k) + "]" + prim, p.state(s, k));
      }
    }
    if (s > 0 && p.t[s] < p.t[s - 1]) c.fail(row("traj_t", s) + prim, "time decreases");
  }
  if (n > 0) {
    const std::string row0 = "/primitives/traj_states[" + std::to_string(base) + "]" + prim;
    if (std::abs(p.state(0, 0)) > kOriginTol || std::abs(p.state(0, 1)) > kOriginTol) {
      c.fail(row0, "sample 0 is at (" + Checker::num(p.state(0, 0)) + ", " + Checker::num(p.state(0, 1)) +
                       "), not at the origin (trajectories are stored translated to the origin)");
    }
    const double want = lib.lattice.heading_angles[static_cast<std::size_t>(p.start_heading)];
    if (std::abs(std::remainder(p.state(0, 2) - want, 2 * M_PI)) > kOriginTol) {
      c.fail(row0, "sample 0 has theta3 = " + Checker::num(p.state(0, 2)) + " rad, not the start heading's angle " +
                       Checker::num(want));
    }
  }
}

// replaced_by (Section IV-B traceability): only on reduced primitives; a chain of kept primitives from
// p's start to p's end, first and last of p's direction. (Its cost bound m is not stored, so not checked.)
void checkReplacement(const Checker& c, const Library& lib, const Primitive& p, std::size_t i) {
  if (p.replaced_by.empty()) return;
  const std::string obj = "/primitives/replaced_by (primitive " + std::to_string(i) + ")";
  if (!p.reduced_away) c.fail(obj, "a primitive that is not reduced_away has a replacement");
  const int64_t P = static_cast<int64_t>(lib.primitives.size());
  int64_t x = 0, y = 0;
  int32_t h = p.start_heading, a = p.start_alpha;
  for (std::size_t k = 0; k < p.replaced_by.size(); ++k) {
    const int32_t j = p.replaced_by[k];
    c.index(obj, j, 0, P, "number of primitives");
    const Primitive& q = lib.primitives[static_cast<std::size_t>(j)];
    if (q.reduced_away) c.fail(obj, "entry " + std::to_string(k) + " is primitive " + std::to_string(j) + ", which is reduced away");
    if (q.start_heading != h || q.start_alpha != a) {
      c.fail(obj, "entry " + std::to_string(k) + " (primitive " + std::to_string(j) +
                      ") does not start where the chain so far ends");
    }
    x += q.dx;
    y += q.dy;
    h = q.end_heading;
    a = q.end_alpha;
  }
  if (x != p.dx || y != p.dy || h != p.end_heading || a != p.end_alpha) {
    c.fail(obj, "the chain does not end at the primitive's end state");
  }
  if (lib.primitives[static_cast<std::size_t>(p.replaced_by.front())].direction != p.direction ||
      lib.primitives[static_cast<std::size_t>(p.replaced_by.back())].direction != p.direction) {
    c.fail(obj, "the chain must start and end with the primitive's direction");
  }
}

void checkPrimitives(const Checker& c, const Library& lib, std::size_t ocp_count) {
  const int64_t H = lib.lattice.headingCount(), A = lib.lattice.alphaCount();
  const std::string hw = "number of headings", aw = "number of alpha_e";
  std::size_t base = 0;
  for (std::size_t i = 0; i < lib.primitives.size(); ++i) {
    const Primitive& p = lib.primitives[i];
    auto at = [i](const char* col) { return Checker::at(std::string("/primitives/") + col, i); };
    c.index(at("start_heading"), p.start_heading, 0, H, hw);
    c.index(at("start_alpha"), p.start_alpha, 0, A, aw);
    c.index(at("end_heading"), p.end_heading, 0, H, hw);
    c.index(at("end_alpha"), p.end_alpha, 0, A, aw);
    const int d = static_cast<int>(p.direction);
    if (d != -1 && d != 1) c.fail(at("direction"), "value " + std::to_string(d) + " is neither -1 nor 1");
    if (p.level < 0) c.fail(at("level"), "value " + std::to_string(p.level) + " is negative");
    c.finiteNonNegative(at("T"), p.T);
    c.finiteNonNegative(at("length_m"), p.length_m);
    c.finiteNonNegative(at("cost"), p.cost);
    c.index(at("ocp"), p.ocp, -1, static_cast<int64_t>(ocp_count), "number of OCP records; -1 = none");
    c.index(at("symmetry"), p.symmetry, 0, 8, "the 8 grid symmetries");
    c.finiteNonNegative(at("verify_pos_err_m"), p.verify_pos_err_m);
    c.finiteNonNegative(at("verify_ang_err_rad"), p.verify_ang_err_rad);
    checkTrajectory(c, lib, p, i, base);
    base += p.t.size();
    checkReplacement(c, lib, p, i);
  }
}

void checkOcps(const Checker& c, const Library& lib) {
  const int64_t H = lib.lattice.headingCount(), A = lib.lattice.alphaCount();
  for (std::size_t i = 0; i < lib.ocps.size(); ++i) {
    const OcpRecord& o = lib.ocps[i];
    auto at = [i](const char* col) { return Checker::at(std::string("/ocps/") + col, i); };
    c.index(at("start_heading"), o.start_heading, 0, H, "number of headings");
    c.index(at("start_alpha"), o.start_alpha, 0, A, "number of alpha_e");
    c.index(at("end_heading"), o.end_heading, 0, H, "number of headings");
    c.index(at("end_alpha"), o.end_alpha, 0, A, "number of alpha_e");
    if (o.level < 0) c.fail(at("level"), "value " + std::to_string(o.level) + " is negative");
    c.index(at("status"), static_cast<int>(o.status), 0, 6, "OcpStatus");
    if (o.iterations < 0) c.fail(at("iterations"), "value " + std::to_string(o.iterations) + " is negative");
    if (o.status == OcpStatus::kSolved) c.finite(at("objective"), o.objective);
    if (o.solve_time_s < 0) {
      c.fail(Checker::at("/provenance/ocp_solve_time_s", i), "value " + Checker::num(o.solve_time_s) + " is negative");
    }
  }
}

void checkHeuristic(const Checker& c, const Library& lib, const HeuristicTable& h) {
  if (h.radius_cells < 0 || h.radius_cells > kMaxRadius) {
    c.fail("/heuristic@radius_cells", "value " + std::to_string(h.radius_cells) + " is out of range [0, " +
                                          std::to_string(kMaxRadius) + "]");
  }
  if (h.start_alpha.size() != h.start_heading.size()) {
    c.fail("/heuristic/start_alpha", std::to_string(h.start_alpha.size()) + " entries for " +
                                         std::to_string(h.start_heading.size()) + " start headings");
  }
  for (std::size_t k = 0; k < h.start_heading.size(); ++k) {
    c.index(Checker::at("/heuristic/start_heading", k), h.start_heading[k], 0, lib.lattice.headingCount(), "number of headings");
    c.index(Checker::at("/heuristic/start_alpha", k), h.start_alpha[k], 0, lib.lattice.alphaCount(), "number of alpha_e");
  }
  c.finiteNonNegative("/heuristic@cost_cap_m", h.cost_cap_m);
  const std::size_t W = 2 * static_cast<std::size_t>(h.radius_cells) + 1;
  const std::size_t want = h.start_heading.size() * W * W * static_cast<std::size_t>(lib.lattice.headingCount()) *
                           static_cast<std::size_t>(lib.lattice.alphaCount());
  if (h.valueCount() != want) {
    c.fail("/heuristic/cost", std::to_string(h.valueCount()) + " values, expected K*W*W*H*A = " + std::to_string(want));
  }
  // In blocks copied out of the table: a mapped table's values need not be aligned, and are copied from
  // the file, so that the check does not make the mapping resident (MappedFloats::copy).
  constexpr std::size_t kBlock = std::size_t{1} << 16;
  std::vector<float> v(std::min(want, kBlock));
  for (std::size_t b = 0; b < want; b += kBlock) {
    const std::size_t n = std::min(want - b, kBlock);
    if (!h.copyValues(b, n, v.data())) {
      c.fail("/heuristic/cost", "cannot read values " + std::to_string(b) + " .. " + std::to_string(b + n - 1) + " from the file");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isnan(v[i]) || v[i] < 0) {
        c.fail("/heuristic/cost (flat index " + std::to_string(b + i) + ")",
               "value " + Checker::num(v[i]) + " is NaN or negative (unreachable is +inf)");
      }
    }
  }
}

}  // namespace

void validateLibrary(const Library& lib, const std::string& file, std::optional<std::size_t> ocp_count) {
  const Checker c(file);
  if (lib.schema_version != kSchemaVersion) {
    c.fail("/@schema_version", "schema_version " + std::to_string(lib.schema_version) +
                                   " is not supported: this code reads and writes schema_version " +
                                   std::to_string(kSchemaVersion) + " only");
  }
  try {
    model::validate(lib.vehicle);
  } catch (const std::invalid_argument& e) {
    c.fail("/vehicle", std::string("invalid vehicle: ") + e.what());
  }
  checkLattice(c, lib.lattice);
  c.finite("/cost@backward_factor", lib.cost.backward_factor);
  if (!(lib.cost.backward_factor > 0)) c.fail("/cost@backward_factor", "must be positive");
  c.finiteNonNegative("/cost@direction_switch_cost", lib.cost.direction_switch_cost);
  checkPrimitives(c, lib, ocp_count.value_or(lib.ocps.size()));
  checkOcps(c, lib);
  const Provenance& pv = lib.provenance;
  const std::pair<const char*, int64_t> counts[] = {{"workers", pv.workers}, {"attempted", pv.attempted},
                                                    {"solved", pv.solved}, {"failed", pv.failed},
                                                    {"rejected", pv.rejected}};
  for (const auto& [name, v] : counts) {
    if (v < 0) c.fail(std::string("/provenance@") + name, "value " + std::to_string(v) + " is negative");
  }
  if (lib.heuristic) checkHeuristic(c, lib, *lib.heuristic);
  if (lib.footprints) detail::checkFootprints(lib, *lib.footprints, file);
  if (lib.bounds) detail::checkBounds(lib, *lib.bounds, file);
}

void validateForPlanning(const Library& lib, const std::string& file, const PlanningTolerances& tol) {
  const Checker c(file);
  if (lib.schema_version != kSchemaVersion) {
    c.fail("/@schema_version", "schema_version " + std::to_string(lib.schema_version) + " is not supported (this code reads " +
                                   std::to_string(kSchemaVersion) + ")");
  }
  try {
    model::validate(lib.vehicle);
  } catch (const std::invalid_argument& e) {
    c.fail("/vehicle", std::string("invalid vehicle: ") + e.what());
  }
  checkLattice(c, lib.lattice);
  checkPlanningLattice(c, lib.lattice);
  c.finite("/cost@backward_factor", lib.cost.backward_factor);
  if (!(lib.cost.backward_factor > 0)) c.fail("/cost@backward_factor", "must be positive");
  c.finiteNonNegative("/cost@direction_switch_cost", lib.cost.direction_switch_cost);
  const int64_t H = lib.lattice.headingCount(), A = lib.lattice.alphaCount();
  std::size_t base = 0;
  for (std::size_t i = 0; i < lib.primitives.size(); ++i) {
    const Primitive& p = lib.primitives[i];
    auto at = [i](const char* col) { return Checker::at(std::string("/primitives/") + col, i); };
    c.index(at("start_heading"), p.start_heading, 0, H, "number of headings");
    c.index(at("start_alpha"), p.start_alpha, 0, A, "number of alpha_e");
    c.index(at("end_heading"), p.end_heading, 0, H, "number of headings");
    c.index(at("end_alpha"), p.end_alpha, 0, A, "number of alpha_e");
    const int d = static_cast<int>(p.direction);
    if (d != -1 && d != 1) c.fail(at("direction"), "value " + std::to_string(d) + " is neither -1 nor 1");
    if (std::abs(p.dx) > kMaxIndex || std::abs(p.dy) > kMaxIndex) {
      c.fail(at("dx"), "displacement (" + std::to_string(p.dx) + ", " + std::to_string(p.dy) + ") cells is beyond +-" +
                           std::to_string(kMaxIndex));
    }
    c.finiteNonNegative(at("length_m"), p.length_m);
    // Samples read on demand are checked when they are read (validatePrimitiveSamples).
    const bool held = !lib.samples_on_demand;
    const std::size_t n = held ? p.t.size() : lib.samples_on_demand->samples(i);
    if (held) checkTrajectory(c, lib, p, i, base);
    checkEnds(c, lib, p, i, base, tol, n, held);
    base += n;
  }
}

void validatePrimitiveSamples(const Library& lib, const Primitive& p, std::size_t i, std::size_t base,
                              const std::string& file, const PlanningTolerances& tol) {
  const Checker c(file);
  checkTrajectory(c, lib, p, i, base);
  if (p.t.size() < 2) {
    c.fail("/primitives/traj_offset (primitive " + std::to_string(i) + ")",
           std::to_string(p.t.size()) + " samples: a trajectory needs at least 2");
  }
  checkEndSamples(c, lib, p, i, base, tol);
}

}  // namespace g2t::schema
