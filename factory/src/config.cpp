// Loading, validating and re-emitting factory configs (YAML). See config.hpp.
#include "g2t/factory/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "g2t/model/equilibrium.hpp"
#include "g2t/factory/targets.hpp"
#include "g2t/factory/text_file.hpp"
#include "g2t/model/lattice.hpp"

namespace g2t::factory {
namespace {

namespace fs = std::filesystem;

std::string join(const std::string& prefix, const std::string& key) { return prefix.empty() ? key : prefix + "." + key; }

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

/// Strict typed access to a YAML tree: every error names the file and the dotted key.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const { throw ConfigError(file_, key, reason); }

  void requireMap(const YAML::Node& n, const std::string& key) const {
    if (!n.IsMap()) fail(key, key.empty() ? "the file must hold a YAML mapping" : "must be a mapping of keys");
  }

  /// Unknown keys (typos) are errors; `allowed` lists the keys this mapping may have.
  void checkKeys(const YAML::Node& map, const std::string& prefix, std::initializer_list<const char*> allowed) const {
    requireMap(map, prefix);
    std::set<std::string> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) fail(prefix, "keys must be plain names");
      const std::string k = kv.first.Scalar();
      // yaml-cpp keeps both entries of a repeated key and map[key] returns the first: refuse it.
      if (!seen.insert(k).second) fail(join(prefix, k), "is given twice");
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; }) == allowed.end()) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(join(prefix, k), "unknown key (allowed here: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& map, const std::string& prefix, const char* key, double fallback, bool required = false) const {
    const YAML::Node n = map[key];
    const std::string k = join(prefix, key);
    if (!n) {
      if (required) fail(k, "is required");
      return fallback;
    }
    return toNumber(n, k);
  }

  double toNumber(const YAML::Node& n, const std::string& k) const {
    if (!n.IsScalar()) fail(k, "must be a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(k, "must be a number, got '" + n.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(k, "must be a finite number, got '" + n.Scalar() + "'");
    return v;
  }

  int integer(const YAML::Node& map, const std::string& prefix, const char* key, int fallback) const {
    const YAML::Node n = map[key];
    return n ? toInteger(n, join(prefix, key)) : fallback;
  }

  int toInteger(const YAML::Node& n, const std::string& k) const {
    if (!n.IsScalar()) fail(k, "must be an integer");
    try {
      return n.as<int>();
    } catch (const YAML::Exception&) {
      fail(k, "must be an integer, got '" + n.Scalar() + "'");
    }
  }

  bool boolean(const YAML::Node& map, const std::string& prefix, const char* key, bool fallback) const {
    const YAML::Node n = map[key];
    if (!n) return fallback;
    const std::string k = join(prefix, key);
    if (!n.IsScalar()) fail(k, "must be true or false");
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(k, "must be true or false, got '" + n.Scalar() + "'");
    }
  }

  std::string string(const YAML::Node& map, const std::string& prefix, const char* key, const std::string& fallback) const {
    const YAML::Node n = map[key];
    if (!n) return fallback;
    if (!n.IsScalar()) fail(join(prefix, key), "must be a string");
    return n.Scalar();
  }

  YAML::Node sequence(const YAML::Node& map, const std::string& prefix, const char* key) const {
    const YAML::Node n = map[key];
    if (n && !n.IsSequence()) fail(join(prefix, key), "must be a list");
    return n;
  }

 private:
  std::string file_;
};

YAML::Node parseYaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, "", "not valid YAML: " + std::string(e.what()));
  }
}

model::BodyRect readRect(const Reader& r, const YAML::Node& n, const std::string& key, const model::BodyRect& d) {
  if (!n) return d;
  r.checkKeys(n, key, {"x_min", "x_max", "width"});
  return {r.number(n, key, "x_min", d.x_min), r.number(n, key, "x_max", d.x_max), r.number(n, key, "width", d.width)};
}

model::VehicleParams readVehicle(const Reader& r, const YAML::Node& v, const std::string& prefix) {
  r.checkKeys(v, prefix, {"name", "geometry", "limits", "footprint"});
  model::VehicleParams p;
  p.name = r.string(v, prefix, "name", p.name);
  if (const YAML::Node g = v["geometry"]) {
    const std::string k = join(prefix, "geometry");
    r.checkKeys(g, k, {"L1", "L2", "L3", "M1"});
    p.geometry.L1 = r.number(g, k, "L1", 0, true);
    p.geometry.L2 = r.number(g, k, "L2", 0, true);
    p.geometry.L3 = r.number(g, k, "L3", 0, true);
    p.geometry.M1 = r.number(g, k, "M1", 0, true);
  } else {
    r.fail(join(prefix, "geometry"), "is required (L1, L2, L3, M1 in metres)");
  }
  if (const YAML::Node l = v["limits"]) {
    const std::string k = join(prefix, "limits");
    r.checkKeys(l, k, {"beta3_max", "beta2_max", "alpha_max", "alpha_margin", "omega_max", "u_max"});
    auto& L = p.limits;
    L.beta3_max = r.number(l, k, "beta3_max", L.beta3_max);
    L.beta2_max = r.number(l, k, "beta2_max", L.beta2_max);
    L.alpha_max = r.number(l, k, "alpha_max", L.alpha_max);
    L.alpha_margin = r.number(l, k, "alpha_margin", L.alpha_margin);
    L.omega_max = r.number(l, k, "omega_max", L.omega_max);
    L.u_max = r.number(l, k, "u_max", L.u_max);
  }
  if (const YAML::Node f = v["footprint"]) {
    const std::string k = join(prefix, "footprint");
    r.checkKeys(f, k, {"trailer", "dolly", "truck"});
    p.footprint.trailer = readRect(r, f["trailer"], join(k, "trailer"), p.footprint.trailer);
    p.footprint.dolly = readRect(r, f["dolly"], join(k, "dolly"), p.footprint.dolly);
    p.footprint.truck = readRect(r, f["truck"], join(k, "truck"), p.footprint.truck);
  }
  try {
    model::validate(p);
  } catch (const std::invalid_argument& e) {
    // model::validate names the field ("geometry.L1 = -1: ..."): keep its key for the message.
    const std::string msg = e.what();
    const std::string field = msg.substr(0, msg.find(' '));
    r.fail(join(prefix, field), msg.substr(msg.find(':') + 2));
  }
  return p;
}

std::vector<double> readAlphaSet(const Reader& r, const YAML::Node& e, const std::string& k, const model::Geometry& g) {
  r.checkKeys(e, k, {"alpha_e", "trailer_radii_m", "straight"});
  const YAML::Node direct = r.sequence(e, k, "alpha_e");
  const YAML::Node radii = r.sequence(e, k, "trailer_radii_m");
  std::vector<double> phi;
  if (direct && radii) r.fail(k, "give either alpha_e or trailer_radii_m, not both");
  if (direct) {
    if (e["straight"]) r.fail(join(k, "straight"), "only goes with trailer_radii_m");
    for (std::size_t i = 0; i < direct.size(); ++i) phi.push_back(r.toNumber(direct[i], join(k, "alpha_e[" + std::to_string(i) + "]")));
  } else if (radii) {
    if (r.boolean(e, k, "straight", true)) phi.push_back(0.0);
    for (std::size_t i = 0; i < radii.size(); ++i) {
      const std::string ki = join(k, "trailer_radii_m[" + std::to_string(i) + "]");
      const double R3 = r.toNumber(radii[i], ki);
      if (R3 <= 0.0) r.fail(ki, "trailer radius must be positive, got " + fmt(R3) + " m");
      const double a = model::steeringForTrailerRadius(g, R3);
      phi.push_back(a);
      phi.push_back(-a);
    }
  } else {
    r.fail(k, "needs alpha_e (rad) or trailer_radii_m (m)");
  }
  std::sort(phi.begin(), phi.end());
  return phi;
}

}  // namespace

model::VehicleParams loadVehicle(const std::string& path) {
  const Reader r(path);
  return readVehicle(r, parseYaml(readTextFile(path, "vehicle"), path), "");
}

FactoryConfig parseConfig(const std::string& text, const std::string& file) {
  const Reader r(file);
  const YAML::Node root = parseYaml(text, file);
  if (!root || root.IsNull()) r.fail("", "is empty");
  r.checkKeys(root, "", {"name", "vehicle", "lattice", "primitives", "cost", "solver", "verification", "reduction"});
  FactoryConfig c;
  c.source_path = file;
  c.name = r.string(root, "", "name", c.name);

  const YAML::Node v = root["vehicle"];
  if (!v) r.fail("vehicle", "is required (a path to a vehicle file or an inline mapping)");
  if (v.IsScalar()) {
    fs::path vp = v.Scalar();
    if (vp.is_relative()) vp = fs::path(file).parent_path() / vp;
    try {
      c.vehicle = loadVehicle(vp.string());
    } catch (const ConfigError& e) {
      throw ConfigError(file, "vehicle", std::string("in ") + e.what());
    }
  } else {
    c.vehicle = readVehicle(r, v, "vehicle");
  }

  const YAML::Node lat = root["lattice"];
  if (!lat) r.fail("lattice", "is required");
  r.checkKeys(lat, "lattice", {"resolution_m", "headings", "equilibria"});
  c.lattice.resolution_m = r.number(lat, "lattice", "resolution_m", 0, true);
  c.lattice.headings = r.integer(lat, "lattice", "headings", c.lattice.headings);
  if (!lat["equilibria"]) r.fail("lattice.equilibria", "is required");
  c.lattice.alpha_e = readAlphaSet(r, lat["equilibria"], "lattice.equilibria", c.vehicle.geometry);

  if (const YAML::Node p = root["primitives"]) {
    r.checkKeys(p, "primitives", {"heading_changes", "levels"});
    if (const YAML::Node hc = r.sequence(p, "primitives", "heading_changes")) {
      c.primitives.heading_changes.clear();
      for (std::size_t i = 0; i < hc.size(); ++i)
        c.primitives.heading_changes.push_back(r.toInteger(hc[i], "primitives.heading_changes[" + std::to_string(i) + "]"));
    }
    if (const YAML::Node lv = r.sequence(p, "primitives", "levels")) {
      c.primitives.levels.clear();
      for (std::size_t i = 0; i < lv.size(); ++i) {
        const std::string k = "primitives.levels[" + std::to_string(i) + "]";
        r.checkKeys(lv[i], k, {"turn_radius_m", "curvature_ramp_L3", "straight_length_m"});
        c.primitives.levels.push_back({r.number(lv[i], k, "turn_radius_m", 0, true), r.number(lv[i], k, "curvature_ramp_L3", 0, true),
                                       r.number(lv[i], k, "straight_length_m", 0, true)});
      }
    }
  }
  if (const YAML::Node n = root["cost"]) {
    r.checkKeys(n, "cost", {"backward_factor", "direction_switch_cost"});
    c.cost.backward_factor = r.number(n, "cost", "backward_factor", c.cost.backward_factor);
    c.cost.direction_switch_cost = r.number(n, "cost", "direction_switch_cost", c.cost.direction_switch_cost);
  }
  if (const YAML::Node n = root["solver"]) {
    r.checkKeys(n, "solver", {"intervals", "time_weight", "max_iterations", "stall_iterations", "tolerance", "time_limit_s",
                              "bound_margin", "retry_intervals"});
    auto& s = c.solver;
    s.intervals = r.integer(n, "solver", "intervals", s.intervals);
    s.time_weight = r.number(n, "solver", "time_weight", s.time_weight);
    s.max_iterations = r.integer(n, "solver", "max_iterations", s.max_iterations);
    s.stall_iterations = r.integer(n, "solver", "stall_iterations", s.stall_iterations);
    s.tolerance = r.number(n, "solver", "tolerance", s.tolerance);
    s.time_limit_s = r.number(n, "solver", "time_limit_s", s.time_limit_s);
    s.bound_margin = r.number(n, "solver", "bound_margin", s.bound_margin);
    s.retry_intervals = r.integer(n, "solver", "retry_intervals", s.retry_intervals);
  }
  if (const YAML::Node n = root["verification"]) {
    r.checkKeys(n, "verification", {"position_tol_m", "angle_tol_rad", "step_m"});
    auto& s = c.verify;
    s.position_tol_m = r.number(n, "verification", "position_tol_m", s.position_tol_m);
    s.angle_tol_rad = r.number(n, "verification", "angle_tol_rad", s.angle_tol_rad);
    s.step_m = r.number(n, "verification", "step_m", s.step_m);
  }
  if (const YAML::Node n = root["reduction"]) {
    r.checkKeys(n, "reduction", {"m", "heuristic_radius_m", "heuristic_cost_cap_m"});
    c.reduction.m = r.number(n, "reduction", "m", c.reduction.m);
    c.reduction.heuristic_radius_m = r.number(n, "reduction", "heuristic_radius_m", c.reduction.heuristic_radius_m);
    c.reduction.heuristic_cost_cap_m = r.number(n, "reduction", "heuristic_cost_cap_m", c.reduction.heuristic_cost_cap_m);
  }
  validate(c);
  return c;
}

FactoryConfig loadConfig(const std::string& path) { return parseConfig(readTextFile(path, "config"), path); }

void validate(const FactoryConfig& c) {
  const Reader r(c.source_path.empty() ? "<config>" : c.source_path);
  try {
    model::validate(c.vehicle);
  } catch (const std::invalid_argument& e) {
    r.fail("vehicle", e.what());
  }
  const auto& g = c.vehicle.geometry;
  const auto& lim = c.vehicle.limits;
  const double res = c.lattice.resolution_m;
  if (!(res > 0.0 && res <= 10.0)) r.fail("lattice.resolution_m", "must be in (0, 10] m, got " + fmt(res));
  try {
    (void)model::gridAlignedHeadings(c.lattice.headings);
  } catch (const std::invalid_argument& e) {
    r.fail("lattice.headings", e.what());
  }
  const auto& phi = c.lattice.alpha_e;
  if (phi.empty()) r.fail("lattice.equilibria", "Phi is empty");
  if (phi.size() > kMaxAlphaValues) {
    r.fail("lattice.equilibria", std::to_string(phi.size()) + " alpha_e values: at most " + std::to_string(kMaxAlphaValues) +
                                     " (the OCP count grows with their square)");
  }
  const double amax = maxEquilibriumSteering(g);
  for (std::size_t i = 0; i < phi.size(); ++i) {
    const double a = phi[i];
    if (i > 0 && !(a > phi[i - 1])) r.fail("lattice.equilibria", "alpha_e values must be distinct (ascending), got " + fmt(a) + " twice");
    if (std::abs(a) >= amax) {
      r.fail("lattice.equilibria", "no circular equilibrium for alpha_e = " + fmt(a) + " rad: |alpha_e| must be below " +
                                       fmt(amax) + " rad for this vehicle (R2 > L3)");
    }
    if (std::abs(a) > lim.alphaBound()) {
      r.fail("lattice.equilibria", "alpha_e = " + fmt(a) + " rad exceeds the steering bound alpha_margin * alpha_max = " +
                                       fmt(lim.alphaBound()) + " rad");
    }
    const model::Equilibrium e = model::equilibrium(g, a);
    if (std::abs(e.beta3e) > lim.beta3_max || std::abs(e.beta2e) > lim.beta2_max) {
      r.fail("lattice.equilibria", "the equilibrium of alpha_e = " + fmt(a) + " rad violates the beta3/beta2 limits");
    }
    if (std::abs(a + phi[phi.size() - 1 - i]) > 1e-12) {
      r.fail("lattice.equilibria", "Phi must be symmetric about 0 (the grid's reflections map alpha_e to -alpha_e); " + fmt(a) +
                                       " has no mirror " + fmt(-a));
    }
  }
  const auto& hc = c.primitives.heading_changes;
  if (hc.empty()) r.fail("primitives.heading_changes", "is empty");
  std::set<int> seen;
  for (int d : hc) {
    if (std::abs(d) > c.lattice.headings / 4) {
      r.fail("primitives.heading_changes", "a change of " + std::to_string(d) + " heading steps is more than 90 degrees (" +
                                               std::to_string(c.lattice.headings / 4) + " steps) in one primitive");
    }
    if (!seen.insert(d).second) r.fail("primitives.heading_changes", "lists " + std::to_string(d) + " twice");
  }
  if (c.primitives.levels.empty()) r.fail("primitives.levels", "needs at least one level");
  if (c.primitives.levels.size() > kMaxLevels) {
    r.fail("primitives.levels", std::to_string(c.primitives.levels.size()) + " levels: at most " + std::to_string(kMaxLevels));
  }
  double tightest_turn = 1e300;
  for (const auto& l : c.primitives.levels) tightest_turn = std::min(tightest_turn, l.turn_radius_m);
  for (std::size_t i = 0; i < c.primitives.levels.size(); ++i) {
    const auto& l = c.primitives.levels[i];
    const std::string k = "primitives.levels[" + std::to_string(i) + "]";
    if (!(l.turn_radius_m > 0.0 && l.turn_radius_m <= kMaxLength_m)) {
      r.fail(k + ".turn_radius_m", "must be in (0, " + fmt(kMaxLength_m) + "] m, got " + fmt(l.turn_radius_m));
    }
    if (!(l.curvature_ramp_L3 > 0.0 && l.curvature_ramp_L3 <= 20.0)) {
      r.fail(k + ".curvature_ramp_L3", "must be in (0, 20] trailer lengths, got " + fmt(l.curvature_ramp_L3));
    }
    if (!(l.straight_length_m > 0.0 && l.straight_length_m <= kMaxLength_m)) {
      r.fail(k + ".straight_length_m", "must be in (0, " + fmt(kMaxLength_m) + "] m, got " + fmt(l.straight_length_m));
    }
  }
  // The posing rule's curvature profile starts and ends at the equilibria's trailer curvature and peaks at
  // 1 / turn_radius_m: an equilibrium curving tighter than a level's turns has no such profile (every OCP of
  // it fails in the solver).
  for (double a : phi) {
    const double kappa = std::abs(trailerCurvature(g, a));
    if (kappa * tightest_turn > 1.0 + 1e-12) {
      r.fail("lattice.equilibria", "alpha_e = " + fmt(a) + " rad gives a trailer radius of " + fmt(1.0 / kappa) +
                                       " m, tighter than the smallest level turn_radius_m " + fmt(tightest_turn) +
                                       " m: the primitives could not turn out of it");
    }
  }
  if (!(c.cost.backward_factor >= 1.0 && c.cost.backward_factor <= 1000.0)) {
    r.fail("cost.backward_factor", "must be in [1, 1000] (the planner's distance heuristic relies on >= 1), got " + fmt(c.cost.backward_factor));
  }
  if (!(c.cost.direction_switch_cost >= 0.0 && c.cost.direction_switch_cost <= kMaxLength_m)) {
    r.fail("cost.direction_switch_cost", "must be in [0, " + fmt(kMaxLength_m) + "] m, got " + fmt(c.cost.direction_switch_cost));
  }
  const auto& s = c.solver;
  if (s.intervals < 4 || s.intervals > 1000) r.fail("solver.intervals", "must be in [4, 1000], got " + std::to_string(s.intervals));
  if (!(s.time_weight >= 0.0 && s.time_weight <= 1e6)) r.fail("solver.time_weight", "must be in [0, 1e6], got " + fmt(s.time_weight));
  if (s.max_iterations < 1 || s.max_iterations > 100000) {
    r.fail("solver.max_iterations", "must be in [1, 100000], got " + std::to_string(s.max_iterations));
  }
  if (s.stall_iterations < 0 || s.stall_iterations > 100000) {
    r.fail("solver.stall_iterations", "must be in [0, 100000] (0 = off), got " + std::to_string(s.stall_iterations));
  }
  if (!(s.tolerance > 0.0 && s.tolerance < 1.0)) r.fail("solver.tolerance", "must be in (0, 1), got " + fmt(s.tolerance));
  if (!(s.time_limit_s > 0.0 && s.time_limit_s <= 3600.0)) r.fail("solver.time_limit_s", "must be in (0, 3600] s, got " + fmt(s.time_limit_s));
  if (s.retry_intervals != 0 && (s.retry_intervals <= s.intervals || s.retry_intervals > 1000)) {
    r.fail("solver.retry_intervals", "must be 0 (no retry) or in (intervals, 1000], got " + std::to_string(s.retry_intervals));
  }
  if (!(s.bound_margin >= 0.0 && s.bound_margin < 0.5)) r.fail("solver.bound_margin", "must be in [0, 0.5), got " + fmt(s.bound_margin));
  const auto& v = c.verify;
  if (!(v.position_tol_m > 0.0)) r.fail("verification.position_tol_m", "must be positive, got " + fmt(v.position_tol_m));
  if (!(v.angle_tol_rad > 0.0)) r.fail("verification.angle_tol_rad", "must be positive, got " + fmt(v.angle_tol_rad));
  if (!(v.step_m > 0.0 && v.step_m <= 0.1)) r.fail("verification.step_m", "must be in (0, 0.1] m, got " + fmt(v.step_m));
  if (!(c.reduction.m >= 1.0 && c.reduction.m <= 100.0)) r.fail("reduction.m", "must be in [1, 100], got " + fmt(c.reduction.m));
  if (!(c.reduction.heuristic_cost_cap_m >= 0.0)) {
    r.fail("reduction.heuristic_cost_cap_m", "must be >= 0 (0 = derived from the radius), got " + fmt(c.reduction.heuristic_cost_cap_m));
  }
  if (!(c.reduction.heuristic_cost_cap_m <= 1e6)) {
    r.fail("reduction.heuristic_cost_cap_m", "must be at most 1e6 m, got " + fmt(c.reduction.heuristic_cost_cap_m));
  }
  const double max_radius = kMaxHeuristicRadiusCells * res;
  if (!(c.reduction.heuristic_radius_m >= 0.0 && c.reduction.heuristic_radius_m <= max_radius)) {
    r.fail("reduction.heuristic_radius_m", "must be in [0, " + fmt(max_radius) + "] m (" + std::to_string(kMaxHeuristicRadiusCells) +
                                               " cells), got " + fmt(c.reduction.heuristic_radius_m));
  }
}

std::string resolvedYaml(const FactoryConfig& c) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  auto rect = [&](const char* name, const model::BodyRect& b) {
    out << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "x_min" << YAML::Value << b.x_min
        << YAML::Key << "x_max" << YAML::Value << b.x_max << YAML::Key << "width" << YAML::Value << b.width << YAML::EndMap;
  };
  const auto& v = c.vehicle;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << c.name;
  out << YAML::Key << "vehicle" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << v.name;
  out << YAML::Key << "geometry" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "L1" << YAML::Value << v.geometry.L1
      << YAML::Key << "L2" << YAML::Value << v.geometry.L2 << YAML::Key << "L3" << YAML::Value << v.geometry.L3 << YAML::Key << "M1"
      << YAML::Value << v.geometry.M1 << YAML::EndMap;
  const auto& l = v.limits;
  out << YAML::Key << "limits" << YAML::Value << YAML::BeginMap << YAML::Key << "beta3_max" << YAML::Value << l.beta3_max << YAML::Key
      << "beta2_max" << YAML::Value << l.beta2_max << YAML::Key << "alpha_max" << YAML::Value << l.alpha_max << YAML::Key
      << "alpha_margin" << YAML::Value << l.alpha_margin << YAML::Key << "omega_max" << YAML::Value << l.omega_max << YAML::Key
      << "u_max" << YAML::Value << l.u_max << YAML::EndMap;
  out << YAML::Key << "footprint" << YAML::Value << YAML::BeginMap;
  rect("trailer", v.footprint.trailer);
  rect("dolly", v.footprint.dolly);
  rect("truck", v.footprint.truck);
  out << YAML::EndMap << YAML::EndMap;
  out << YAML::Key << "lattice" << YAML::Value << YAML::BeginMap << YAML::Key << "resolution_m" << YAML::Value << c.lattice.resolution_m
      << YAML::Key << "headings" << YAML::Value << c.lattice.headings << YAML::Key << "equilibria" << YAML::Value << YAML::BeginMap
      << YAML::Key << "alpha_e" << YAML::Value << YAML::Flow << c.lattice.alpha_e << YAML::EndMap << YAML::EndMap;
  out << YAML::Key << "primitives" << YAML::Value << YAML::BeginMap << YAML::Key << "heading_changes" << YAML::Value << YAML::Flow
      << c.primitives.heading_changes << YAML::Key << "levels" << YAML::Value << YAML::BeginSeq;
  for (const auto& lv : c.primitives.levels) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "turn_radius_m" << YAML::Value << lv.turn_radius_m << YAML::Key
        << "curvature_ramp_L3" << YAML::Value << lv.curvature_ramp_L3 << YAML::Key << "straight_length_m" << YAML::Value << lv.straight_length_m << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  out << YAML::Key << "cost" << YAML::Value << YAML::BeginMap << YAML::Key << "backward_factor" << YAML::Value << c.cost.backward_factor
      << YAML::Key << "direction_switch_cost" << YAML::Value << c.cost.direction_switch_cost << YAML::EndMap;
  const auto& s = c.solver;
  out << YAML::Key << "solver" << YAML::Value << YAML::BeginMap << YAML::Key << "intervals" << YAML::Value << s.intervals << YAML::Key
      << "time_weight" << YAML::Value << s.time_weight << YAML::Key << "max_iterations" << YAML::Value << s.max_iterations
      << YAML::Key << "stall_iterations" << YAML::Value << s.stall_iterations
      << YAML::Key << "tolerance" << YAML::Value << s.tolerance << YAML::Key << "time_limit_s" << YAML::Value << s.time_limit_s
      << YAML::Key << "bound_margin" << YAML::Value << s.bound_margin << YAML::Key << "retry_intervals" << YAML::Value
      << s.retry_intervals << YAML::EndMap;
  out << YAML::Key << "verification" << YAML::Value << YAML::BeginMap << YAML::Key << "position_tol_m" << YAML::Value
      << c.verify.position_tol_m << YAML::Key << "angle_tol_rad" << YAML::Value << c.verify.angle_tol_rad << YAML::Key << "step_m"
      << YAML::Value << c.verify.step_m << YAML::EndMap;
  out << YAML::Key << "reduction" << YAML::Value << YAML::BeginMap << YAML::Key << "m" << YAML::Value << c.reduction.m << YAML::Key
      << "heuristic_radius_m" << YAML::Value << c.reduction.heuristic_radius_m << YAML::Key << "heuristic_cost_cap_m" << YAML::Value
      << c.reduction.heuristic_cost_cap_m << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace g2t::factory
