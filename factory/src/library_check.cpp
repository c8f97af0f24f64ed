// `lattice-factory verify`: independent re-simulation and library-wide checks. See library_check.hpp.
// Deliberately shares no code with the factory's acceptance path (verify.cpp, ocp::controlAt,
// model::integrate, model::stateRate): its own eq. (1), RK4 and control interpolation.
#include "g2t/factory/library_check.hpp"

#include "g2t/runtime/stored_tables.hpp"

#include <oneapi/tbb/parallel_for.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "g2t/model/lattice.hpp"
#include "g2t/schema/library_io.hpp"

namespace g2t::factory {
namespace {

using Vec7 = std::array<double, 7>;  // x3 y3 theta3 beta3 beta2 alpha omega
enum { X3, Y3, TH3, B3, B2, AL, OM };

/// Eq. (1) of Ljungqvist et al. for truck speed v = +1, extended by alpha' = omega, omega' = u.
Vec7 rate(const model::Geometry& g, const Vec7& s, double u) {
  const double tan_a = std::tan(s[AL]), cos_b2 = std::cos(s[B2]), sin_b3 = std::sin(s[B3]);
  const double c = 1.0 + g.M1 / g.L1 * std::tan(s[B2]) * tan_a;
  const double v3 = std::cos(s[B3]) * cos_b2 * c;
  Vec7 d;
  d[X3] = v3 * std::cos(s[TH3]);
  d[Y3] = v3 * std::sin(s[TH3]);
  d[TH3] = sin_b3 * cos_b2 * c / g.L3;
  d[B3] = cos_b2 * ((std::tan(s[B2]) - g.M1 / g.L1 * tan_a) / g.L2 - sin_b3 * c / g.L3);
  d[B2] = tan_a / g.L1 - std::sin(s[B2]) / g.L2 + g.M1 / (g.L1 * g.L2) * cos_b2 * tan_a;
  d[AL] = s[OM];
  d[OM] = u;
  return d;
}

Vec7 axpy(const Vec7& x, double a, const Vec7& y) {
  Vec7 r;
  for (int i = 0; i < 7; ++i) r[i] = x[i] + a * y[i];
  return r;
}

/// A forward-time trajectory to re-simulate: sample times, stored states and controls.
struct Track {
  std::vector<double> t, u;
  std::vector<Vec7> x;
};

/// Steering acceleration at time t: the quadratic through the samples (2k, 2k+1, 2k+2) of the pair of
/// intervals containing t (Hermite-Simpson: knot, midpoint, knot); linear if the count is even.
double controlAt(const Track& tr, std::size_t seg, double t) {
  const std::size_t n = tr.t.size();
  if (n % 2 == 1 && n >= 3) {
    const std::size_t k = std::min(seg / 2 * 2, n - 3);
    const double t0 = tr.t[k], t1 = tr.t[k + 1], t2 = tr.t[k + 2];
    if (t0 < t1 && t1 < t2) {
      return tr.u[k] * (t - t1) * (t - t2) / ((t0 - t1) * (t0 - t2)) + tr.u[k + 1] * (t - t0) * (t - t2) / ((t1 - t0) * (t1 - t2)) +
             tr.u[k + 2] * (t - t0) * (t - t1) / ((t2 - t0) * (t2 - t1));
    }
  }
  const std::size_t k = std::min(seg, n - 2);
  const double h = tr.t[k + 1] - tr.t[k];
  const double w = h > 0.0 ? (t - tr.t[k]) / h : 0.0;
  return tr.u[k] + w * (tr.u[k + 1] - tr.u[k]);
}

struct Resim {
  Vec7 end{};
  double sample_dev = 0.0;  ///< largest |stored - re-simulated| over the samples (m or rad)
  int sample_dev_at = -1;
  double length = 0.0;      ///< trailer path length, Simpson on each RK4 step
  double bound_excess = -1e300;
  std::string bound;
  bool finite = true;
};

Resim resimulate(const model::VehicleParams& v, const Track& tr, const Vec7& x0, double step) {
  const model::Geometry& g = v.geometry;
  const model::Limits& L = v.limits;
  Resim r;
  auto bounds = [&](const Vec7& s, double u) {
    const std::pair<double, const char*> checks[] = {{std::abs(s[B3]) - L.beta3_max, "beta3"},
                                                      {std::abs(s[B2]) - L.beta2_max, "beta2"},
                                                      {std::abs(s[AL]) - L.alpha_margin * L.alpha_max, "alpha"},
                                                      {std::abs(s[OM]) - L.omega_max, "omega"},
                                                      {std::abs(u) - L.u_max, "u"}};
    for (const auto& [e, name] : checks) {
      if (e > r.bound_excess) {
        r.bound_excess = e;
        r.bound = name;
      }
    }
  };
  auto speed3 = [&](const Vec7& s) {
    const Vec7 d = rate(g, s, 0.0);
    return std::hypot(d[X3], d[Y3]);
  };
  Vec7 x = x0;
  const std::size_t n = tr.t.size();
  auto deviation = [&](std::size_t j) {
    double dev = std::max(std::abs(x[X3] - tr.x[j][X3]), std::abs(x[Y3] - tr.x[j][Y3]));
    dev = std::max(dev, std::abs(std::remainder(x[TH3] - tr.x[j][TH3], 2 * M_PI)));
    for (int i : {B3, B2, AL, OM}) dev = std::max(dev, std::abs(x[i] - tr.x[j][i]));
    if (!(dev <= r.sample_dev)) {
      r.sample_dev = std::isfinite(dev) ? dev : 1e300;
      r.sample_dev_at = static_cast<int>(j);
    }
  };
  deviation(0);
  bounds(x, tr.u[0]);
  for (std::size_t j = 0; j + 1 < n; ++j) {
    const double span = tr.t[j + 1] - tr.t[j];
    const int steps = span > 0.0 ? std::max(1, static_cast<int>(std::ceil(span / step))) : 0;
    const double h = steps ? span / steps : 0.0;
    for (int k = 0; k < steps; ++k) {
      const double t = tr.t[j] + k * h;
      const double ua = controlAt(tr, j, t), um = controlAt(tr, j, t + 0.5 * h), ub = controlAt(tr, j, t + h);
      const Vec7 k1 = rate(g, x, ua);
      const Vec7 k2 = rate(g, axpy(x, 0.5 * h, k1), um);
      const Vec7 k3 = rate(g, axpy(x, 0.5 * h, k2), um);
      const Vec7 k4 = rate(g, axpy(x, h, k3), ub);
      const Vec7 mid = axpy(x, 0.5 * h, k2);
      const double sa = speed3(x), sm = speed3(mid);
      for (int i = 0; i < 7; ++i) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      r.length += h / 6.0 * (sa + 4 * sm + speed3(x));
      bounds(mid, um);
      bounds(x, ub);
    }
    deviation(j + 1);
  }
  r.end = x;
  for (double c : x) r.finite = r.finite && std::isfinite(c);
  return r;
}

Vec7 latticeState(const schema::LatticeInfo& l, int dx, int dy, int heading, int alpha) {
  return {dx * l.resolution_m, dy * l.resolution_m, l.heading_angles[heading], l.beta3e[alpha], l.beta2e[alpha], l.alpha_e[alpha], 0.0};
}

/// The primitive as a forward-time track: forward ones as stored; backward ones reversed by Theorem 1
/// (x(t) = x_b(T - t) with omega negated, u(t) = u_b(T - t)).
Track trackOf(const schema::Primitive& p) {
  Track tr;
  const std::size_t n = p.t.size();
  tr.t.resize(n);
  tr.u.resize(n);
  tr.x.resize(n);
  const bool back = p.direction == schema::Direction::kBackward;
  const double T = p.t.back();
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t src = back ? n - 1 - j : j;
    tr.t[j] = back ? T - p.t[src] : p.t[src];
    tr.u[j] = p.u.empty() ? 0.0 : p.u[src];
    for (int i = 0; i < 7; ++i) tr.x[j][i] = p.state(src, i);
    if (back) tr.x[j][OM] = -tr.x[j][OM];
  }
  return tr;
}

class Recorder {
 public:
  Recorder(LibraryCheckReport& r, std::size_t max_listed) : r_(r), max_(max_listed) {}
  void fail(const std::string& check, const std::string& what) {
    ++r_.failure_counts[check];
    if (r_.failures.size() < max_) r_.failures.push_back(check + ": " + what);
  }

 private:
  LibraryCheckReport& r_;
  std::size_t max_;
};

std::string primName(std::size_t i, const schema::Primitive& p) {
  std::ostringstream os;
  os << "primitive " << i << " (" << (p.direction == schema::Direction::kForward ? "forward" : "backward") << ", heading "
     << p.start_heading << " alpha " << p.start_alpha << " -> heading " << p.end_heading << " alpha " << p.end_alpha << ", d = ("
     << p.dx << ", " << p.dy << "))";
  return os.str();
}

bool usable(const schema::Primitive& p) {
  return p.t.size() >= 2 && p.states.size() == 7 * p.t.size() && (p.u.empty() || p.u.size() == p.t.size());
}

/// The re-simulation of primitive p in its forward-time track (see trackOf), which starts where the
/// motion it was made from starts.
Resim resimulate(const schema::Library& lib, const schema::Primitive& p, double step) {
  const schema::LatticeInfo& l = lib.lattice;
  const bool back = p.direction == schema::Direction::kBackward;
  const Vec7 from = back ? latticeState(l, p.dx, p.dy, p.end_heading, p.end_alpha) : latticeState(l, 0, 0, p.start_heading, p.start_alpha);
  return resimulate(lib.vehicle, trackOf(p), from, step);
}

void checkPrimitive(const schema::Library& lib, std::size_t i, const Resim& r, const LibraryCheckOptions& o,
                    LibraryCheckReport& rep, Recorder& rec) {
  const schema::Primitive& p = lib.primitives[i];
  const schema::LatticeInfo& l = lib.lattice;
  const std::string who = primName(i, p);
  if (!usable(p)) {
    rec.fail("trajectory", who + ": no usable trajectory samples");
    return;
  }
  const bool back = p.direction == schema::Direction::kBackward;
  const Vec7 to = back ? latticeState(l, 0, 0, p.start_heading, p.start_alpha) : latticeState(l, p.dx, p.dy, p.end_heading, p.end_alpha);
  ++rep.resimulated;
  const double pos = std::hypot(r.end[X3] - to[X3], r.end[Y3] - to[Y3]);
  double ang = std::abs(std::remainder(r.end[TH3] - to[TH3], 2 * M_PI));
  for (int k : {B3, B2, AL, OM}) ang = std::max(ang, std::abs(r.end[k] - to[k]));
  if (!r.finite) {
    rec.fail("end state", who + ": the re-simulation is not finite");
  } else {
    rep.worst_end_position_m = std::max(rep.worst_end_position_m, pos);
    rep.worst_end_angle_rad = std::max(rep.worst_end_angle_rad, ang);
    if (pos > rep.position_tol_m || ang > rep.angle_tol_rad) {
      std::ostringstream os;
      os << who << ": re-simulated end misses its lattice state by " << pos << " m, " << ang << " rad (tolerance "
         << rep.position_tol_m << " m, " << rep.angle_tol_rad << " rad)";
      rec.fail("end state", os.str());
    }
  }
  rep.worst_sample_dev = std::max(rep.worst_sample_dev, r.sample_dev);
  if (r.sample_dev > o.sample_tol) {
    std::ostringstream os;
    os << who << ": stored sample " << (back ? p.t.size() - 1 - r.sample_dev_at : r.sample_dev_at) << " is " << r.sample_dev
       << " (m or rad) off the re-simulated trajectory (tolerance " << o.sample_tol << ")";
    rec.fail("samples", os.str());
  }
  if (r.bound_excess > rep.worst_bound_excess) {
    rep.worst_bound_excess = r.bound_excess;
    rep.worst_bound = r.bound;
  }
  if (r.bound_excess > o.bound_slack) {
    std::ostringstream os;
    os << who << ": |" << r.bound << "| exceeds its bound of eq. (4) by " << r.bound_excess;
    rec.fail("bounds", os.str());
  }
  const double rel = std::abs(r.length - p.length_m) / std::max(1.0, p.length_m);
  rep.worst_length_rel = std::max(rep.worst_length_rel, rel);
  if (!(rel <= o.length_rel_tol)) {
    std::ostringstream os;
    os << who << ": length_m = " << p.length_m << " m, the re-simulated trailer path is " << r.length << " m";
    rec.fail("length", os.str());
  }
  const double want = p.length_m * (back ? lib.cost.backward_factor : 1.0);
  if (!(std::abs(p.cost - want) <= 1e-9 * std::max(1.0, want))) {
    std::ostringstream os;
    os << who << ": cost = " << p.cost << ", length_m x factor = " << want;
    rec.fail("cost", os.str());
  }
}

using Key = std::tuple<int, int, int, int, int, int, int>;  // start h, a, end h, a, dx, dy, direction
Key keyOf(const schema::Primitive& p) {
  return {p.start_heading, p.start_alpha, p.end_heading, p.end_alpha, p.dx, p.dy, static_cast<int>(p.direction)};
}

void checkSymmetry(const schema::Library& lib, Recorder& rec) {
  const schema::LatticeInfo& l = lib.lattice;
  const int H = l.headingCount(), A = l.alphaCount();
  const auto syms = model::gridSymmetries();
  // Heading and alpha images under each symmetry; -1 = none in the lattice.
  std::vector<int> head(8 * H, -1), alpha(8 * A, -1);
  for (int s = 0; s < 8; ++s) {
    for (int k = 0; k < H; ++k) {
      const model::GridVec v = syms[s].apply(l.heading_vectors[k]);
      for (int j = 0; j < H; ++j) {
        if (l.heading_vectors[j] == v) head[s * H + k] = j;
      }
    }
    for (int a = 0; a < A; ++a) {
      const double img = syms[s].reflects() ? -l.alpha_e[a] : l.alpha_e[a];
      for (int b = 0; b < A; ++b) {
        if (std::abs(l.alpha_e[b] - img) <= 1e-9) alpha[s * A + a] = b;
      }
    }
  }
  std::set<Key> kept;
  for (const auto& p : lib.primitives) {
    if (!p.reduced_away) kept.insert(keyOf(p));
  }
  for (std::size_t i = 0; i < lib.primitives.size(); ++i) {
    const schema::Primitive& p = lib.primitives[i];
    if (p.reduced_away) continue;
    for (int s = 1; s < 8; ++s) {
      const int sh = head[s * H + p.start_heading], eh = head[s * H + p.end_heading];
      const int sa = alpha[s * A + p.start_alpha], ea = alpha[s * A + p.end_alpha];
      const model::GridVec d = syms[s].apply({p.dx, p.dy});
      if (sh < 0 || eh < 0 || sa < 0 || ea < 0 || !kept.count({sh, sa, eh, ea, d.x, d.y, static_cast<int>(p.direction)})) {
        rec.fail("symmetry", primName(i, p) + ": its image under grid symmetry " + std::to_string(s) + " is not in the kept set");
        break;
      }
    }
  }
}

void checkHeuristic(const schema::Library& lib, LibraryCheckReport& rep, Recorder& rec) {
  if (!lib.heuristic) return;
  const schema::HeuristicTable& h = *lib.heuristic;
  const schema::LatticeInfo& l = lib.lattice;
  const std::size_t HA = static_cast<std::size_t>(l.headingCount()) * l.alphaCount();
  const int R = h.radius_cells;
  std::map<std::pair<int, int>, std::vector<std::size_t>> from;  // kept primitives by start state
  for (std::size_t i = 0; i < lib.primitives.size(); ++i) {
    const auto& p = lib.primitives[i];
    if (!p.reduced_away) from[{p.start_heading, p.start_alpha}].push_back(i);
  }
  const double sw = lib.cost.direction_switch_cost;
  for (std::size_t k = 0; k < h.start_heading.size(); ++k) {
    auto check = [&](int dx, int dy, int eh, int ea, double cost, const std::string& path) {
      if (std::abs(dx) > R || std::abs(dy) > R) return;
      const float v = h.value(h.index(k, static_cast<std::size_t>(eh) * l.alphaCount() + ea, HA, dx, dy));
      ++rep.heuristic_entries_checked;
      if (!(v <= cost * (1.0 + 1e-6) + 1e-6)) {
        std::ostringstream os;
        os << "slab " << k << " (heading " << h.start_heading[k] << ", alpha " << h.start_alpha[k] << ") to d = (" << dx << ", "
           << dy << "), heading " << eh << ", alpha " << ea << ": table says " << v << " m, but " << path << " costs " << cost << " m";
        rec.fail("heuristic", os.str());
      }
    };
    const auto first = from.find({h.start_heading[k], h.start_alpha[k]});
    if (first == from.end()) continue;
    for (std::size_t i : first->second) {
      const auto& p = lib.primitives[i];
      check(p.dx, p.dy, p.end_heading, p.end_alpha, p.cost, "primitive " + std::to_string(i));
      const auto second = from.find({p.end_heading, p.end_alpha});
      if (second == from.end()) continue;
      for (std::size_t j : second->second) {
        const auto& q = lib.primitives[j];
        const double c = p.cost + q.cost + (p.direction != q.direction ? sw : 0.0);
        check(p.dx + q.dx, p.dy + q.dy, q.end_heading, q.end_alpha, c,
              "primitives " + std::to_string(i) + " then " + std::to_string(j));
      }
    }
  }
}

/// The stored swept-footprint table (/footprints) against the runtime's own build of it: same key (the
/// inputs it was built from are this library's) and every value equal.
void checkFootprints(const schema::Library& lib, LibraryCheckReport& rep, Recorder& rec) {
  if (!lib.footprints) return;
  const schema::FootprintTable& s = *lib.footprints;
  runtime::ContextOptions ctx;
  ctx.checker_resolution_m = s.map_resolution_m;
  schema::FootprintTable t;
  try {
    t = runtime::storedFootprintTable(lib, ctx);
  } catch (const std::exception& e) {
    rec.fail("footprints", std::string("cannot rebuild the table: ") + e.what());
    return;
  }
  rep.footprints_checked = t.footprints();
  auto same = [](const auto& a, const auto& b, auto eq) { return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), eq); };
  const bool runs = same(s.runs, t.runs, [](const schema::FootprintRun& a, const schema::FootprintRun& b) {
    return a.dy == b.dy && a.dx_begin == b.dx_begin && a.dx_end == b.dx_end;
  });
  const bool blocks = same(s.blocks, t.blocks, [](const schema::FootprintBlock& a, const schema::FootprintBlock& b) {
    return a.cx == b.cx && a.cy == b.cy && a.r2 == b.r2 && a.run_begin == b.run_begin && a.run_count == b.run_count &&
           a.dx_begin == b.dx_begin;
  });
  const bool boxes = same(s.box, t.box, [](const schema::CellBox& a, const schema::CellBox& b) {
    return a.min_dx == b.min_dx && a.max_dx == b.max_dx && a.min_dy == b.min_dy && a.max_dy == b.max_dy;
  });
  const std::pair<const char*, bool> parts[] = {
      {"version", s.version == t.version}, {"key (inputs the table was built from)", s.key == t.key},
      {"block_cells", s.block_cells == t.block_cells}, {"total_cells", s.total_cells == t.total_cells},
      {"reused_motions", s.reused_motions == t.reused_motions}, {"runs", runs}, {"blocks", blocks},
      {"run_offset", s.run_offset == t.run_offset}, {"block_offset", s.block_offset == t.block_offset}, {"box", boxes}};
  for (const auto& [what, ok] : parts) {
    if (!ok) rec.fail("footprints", std::string("/footprints: ") + what + " differs from the runtime's rebuild of the table");
  }
}

/// The stored heuristic bound tables (/bounds) against the runtime's own computation from this library's
/// primitives and samples (the heading rate too, which the key does not cover): every value equal.
void checkBounds(const schema::Library& lib, LibraryCheckReport& rep, Recorder& rec) {
  if (!lib.bounds) return;
  const schema::BoundTable& s = *lib.bounds;
  runtime::ContextOptions ctx;
  ctx.informed.directions = s.directions;
  ctx.informed.lateral_offset_cells = s.lateral_offset_cells;
  schema::BoundTable t;
  try {
    t = runtime::storedBoundTable(lib, ctx);
  } catch (const std::exception& e) {
    rec.fail("bounds", std::string("cannot recompute the tables: ") + e.what());
    return;
  }
  rep.bound_values_checked = t.directional.size() + t.lateral.size() + 1;
  auto bits = [](const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
  };
  const std::pair<const char*, bool> parts[] = {
      {"version", s.version == t.version}, {"key (inputs the tables were computed from)", s.key == t.key},
      {"heading_rate", s.heading_rate == t.heading_rate}, {"lateral_tables", s.lateral_tables == t.lateral_tables},
      {"directional", bits(s.directional, t.directional)}, {"lateral", bits(s.lateral, t.lateral)}};
  for (const auto& [what, ok] : parts) {
    if (!ok) rec.fail("bounds", std::string("/bounds: ") + what + " differs from the runtime's recomputation");
  }
}

void checkReduction(const schema::Library& lib, LibraryCheckReport& rep, Recorder& rec) {
  const double sw = lib.cost.direction_switch_cost;
  for (std::size_t i = 0; i < lib.primitives.size(); ++i) {
    const schema::Primitive& p = lib.primitives[i];
    if (!p.reduced_away || p.replaced_by.empty()) continue;
    ++rep.reduced_checked;
    int x = 0, y = 0, hd = p.start_heading, al = p.start_alpha;
    double cost = 0.0;
    bool linked = true;
    const schema::Primitive* prev = nullptr;
    for (int32_t j : p.replaced_by) {
      if (j < 0 || static_cast<std::size_t>(j) >= lib.primitives.size()) {
        linked = false;
        break;
      }
      const schema::Primitive& q = lib.primitives[j];
      if (q.reduced_away || q.start_heading != hd || q.start_alpha != al) linked = false;
      x += q.dx;
      y += q.dy;
      hd = q.end_heading;
      al = q.end_alpha;
      cost += q.cost + (prev && prev->direction != q.direction ? sw : 0.0);
      prev = &q;
    }
    if (!linked || x != p.dx || y != p.dy || hd != p.end_heading || al != p.end_alpha) {
      rec.fail("reduction", primName(i, p) + ": its replacement chain does not lead from its start to its end");
      continue;
    }
    const double ratio = cost / p.cost;
    rep.worst_reduction_ratio = std::max(rep.worst_reduction_ratio, ratio);
    if (rep.reduction_m > 0.0 && !(ratio <= rep.reduction_m * (1.0 + 1e-9))) {
      std::ostringstream os;
      os << primName(i, p) << ": its replacement costs " << cost << " m = " << ratio << " x its cost, above m = " << rep.reduction_m;
      rec.fail("reduction", os.str());
    }
  }
}

/// Tolerances and m from the recorded config (provenance); the options' defaults when absent.
void readRecordedSettings(const schema::Library& lib, const LibraryCheckOptions& o, LibraryCheckReport& rep, Recorder& rec) {
  rep.position_tol_m = o.position_tol_m * o.tol_factor;
  rep.angle_tol_rad = o.angle_tol_rad * o.tol_factor;
  if (lib.provenance.config_text.empty()) return;
  try {
    const YAML::Node c = YAML::Load(lib.provenance.config_text);
    if (const YAML::Node v = c["verification"]) {
      if (v["position_tol_m"]) rep.position_tol_m = v["position_tol_m"].as<double>() * o.tol_factor;
      if (v["angle_tol_rad"]) rep.angle_tol_rad = v["angle_tol_rad"].as<double>() * o.tol_factor;
    }
    if (c["reduction"] && c["reduction"]["m"]) rep.reduction_m = c["reduction"]["m"].as<double>();
  } catch (const YAML::Exception& e) {
    rec.fail("provenance", std::string("the recorded config is not readable YAML: ") + e.what());
  }
  if (!(rep.position_tol_m > 0.0 && rep.angle_tol_rad > 0.0)) rec.fail("provenance", "recorded tolerances are not positive");
}

}  // namespace

LibraryCheckReport checkLibrary(const schema::Library& lib, const LibraryCheckOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  LibraryCheckReport rep;
  Recorder rec(rep, options.max_listed);
  readRecordedSettings(lib, options, rep, rec);
  rep.primitives = lib.primitives.size();
  // The re-simulations are independent: in parallel (TBB, all cores), judged afterwards in order.
  std::vector<Resim> sims(lib.primitives.size());
  tbb::parallel_for(std::size_t{0}, lib.primitives.size(), [&](std::size_t i) {
    if (usable(lib.primitives[i])) sims[i] = resimulate(lib, lib.primitives[i], options.step_m);
  });
  for (std::size_t i = 0; i < lib.primitives.size(); ++i) {
    rep.kept += lib.primitives[i].reduced_away ? 0 : 1;
    checkPrimitive(lib, i, sims[i], options, rep, rec);
  }
  checkSymmetry(lib, rec);
  checkHeuristic(lib, rep, rec);
  checkFootprints(lib, rep, rec);
  checkBounds(lib, rep, rec);
  checkReduction(lib, rep, rec);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

LibraryCheckReport checkLibraryFile(const std::string& path, const LibraryCheckOptions& options, schema::Library* out) {
  const auto t0 = std::chrono::steady_clock::now();
  schema::Library lib;
  try {
    lib = schema::readLibrary(path);
  } catch (const std::exception& e) {
    LibraryCheckReport rep;
    rep.file = path;
    Recorder(rep, options.max_listed).fail("read", e.what());
    return rep;
  }
  LibraryCheckReport rep = checkLibrary(lib, options);
  rep.file = path;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (out) *out = std::move(lib);
  return rep;
}

std::string toText(const LibraryCheckReport& r) {
  std::ostringstream os;
  os.precision(3);
  os << "verify " << r.file << ": " << (r.ok() ? "PASSED" : "FAILED") << " in " << r.seconds << " s\n";
  os << "  primitives: " << r.primitives << " (" << r.kept << " kept), re-simulated " << r.resimulated << "\n";
  os << "  worst end error: " << r.worst_end_position_m << " m, " << r.worst_end_angle_rad << " rad (tolerance "
     << r.position_tol_m << " m, " << r.angle_tol_rad << " rad)\n";
  os << "  worst stored sample off the re-simulation: " << r.worst_sample_dev << "\n";
  os << "  worst bound margin: " << (r.worst_bound.empty() ? "-" : r.worst_bound) << " " << r.worst_bound_excess << "\n";
  os << "  worst length mismatch (relative): " << r.worst_length_rel << "\n";
  os << "  heuristic entries checked against known paths: " << r.heuristic_entries_checked << "\n";
  os << "  stored footprints checked against the runtime's rebuild: " << r.footprints_checked << "\n";
  os << "  stored bound values checked against the runtime's recomputation: " << r.bound_values_checked << "\n";
  os << "  reduction chains checked: " << r.reduced_checked << ", worst cost ratio " << r.worst_reduction_ratio << " (m = "
     << r.reduction_m << ")\n";
  if (!r.ok()) {
    os << "  failures:";
    for (const auto& [check, n] : r.failure_counts) os << " " << check << " " << n;
    os << "\n";
    for (const auto& f : r.failures) os << "  - " << f << "\n";
  }
  return os.str();
}

}  // namespace g2t::factory
