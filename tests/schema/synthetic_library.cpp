// Test helpers: see synthetic_library.hpp.
#include "synthetic_library.hpp"

#include "temp_dir.hpp"

#include <dirent.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "g2t/model/equilibrium.hpp"
#include "g2t/model/integrate.hpp"
#include "g2t/model/lattice.hpp"

namespace g2t::schema::test {
namespace {

Primitive makePrimitive(const Library& lib, int sh, int sa, int j, int samples) {
  const LatticeInfo& l = lib.lattice;
  Primitive p;
  p.start_heading = sh;
  p.start_alpha = sa;
  p.end_heading = (sh + j) % l.headingCount();
  p.end_alpha = (sa + j) % l.alphaCount();
  p.dx = 3 + j;
  p.dy = j % 2 == 0 ? -j : j;
  p.direction = j % 2 == 0 ? Direction::kForward : Direction::kBackward;
  p.level = static_cast<int8_t>(j % 3);
  p.T = 4.0 + 0.37 * j;
  model::State<double> x;
  x << 0.0, 0.0, l.heading_angles[sh], l.beta3e[sa], l.beta2e[sa], l.alpha_e[sa], 0.0;
  const double v = static_cast<double>(p.direction);
  const double h = p.T / (samples - 1);
  auto u = [j](double t) { return 0.05 * std::sin(0.7 * t + j); };
  double len = 0.0;
  for (int s = 0; s < samples; ++s) {
    const double t = s * h;
    p.t.push_back(t);
    for (int k = 0; k < 7; ++k) p.states.push_back(x(k));
    p.u.push_back(u(t));
    if (s + 1 < samples) {
      len += h * model::trailerSpeed(lib.vehicle.geometry, x);
      x = model::rk4Step(lib.vehicle.geometry, x, t, h, v, u);
    }
  }
  p.length_m = len;
  p.cost = p.direction == Direction::kBackward ? len * lib.cost.backward_factor : len;
  p.ocp = j % 5;
  p.symmetry = static_cast<int8_t>(j % 8);
  p.verify_pos_err_m = 1e-9 * (j + 1);
  p.verify_ang_err_rad = 3e-10 * (j + 1);
  p.reduced_away = j % 4 == 3;
  return p;
}

}  // namespace

Library syntheticLibrary(int per_start, int samples, bool with_heuristic) {
  Library lib;
  lib.vehicle.name = "synthetic rig";
  lib.vehicle.geometry.M1 = 1.03;
  lib.vehicle.footprint.dolly = {-1.1, 0.9, 2.05};
  const model::HeadingSet hs = model::gridAlignedHeadings(16);
  lib.lattice.resolution_m = 0.5;
  lib.lattice.heading_vectors = hs.vectors;
  lib.lattice.heading_angles = hs.angles;
  for (double a : {-0.2117, 0.0, 0.2117}) {
    const model::Equilibrium e = model::equilibrium(lib.vehicle.geometry, a);
    lib.lattice.alpha_e.push_back(a);
    lib.lattice.beta3e.push_back(e.beta3e);
    lib.lattice.beta2e.push_back(e.beta2e);
  }
  lib.cost.backward_factor = 1.5;
  lib.cost.direction_switch_cost = 7.25;
  for (int sh = 0; sh < lib.lattice.headingCount(); ++sh) {
    for (int sa = 0; sa < lib.lattice.alphaCount(); ++sa) {
      for (int j = 0; j < per_start; ++j) lib.primitives.push_back(makePrimitive(lib, sh, sa, j, samples));
    }
  }
  const OcpStatus statuses[] = {OcpStatus::kSolved,  OcpStatus::kInfeasible, OcpStatus::kFailed,
                                OcpStatus::kTimeout, OcpStatus::kCrashed,    OcpStatus::kRejected};
  for (int i = 0; i < 6; ++i) {
    OcpRecord o;
    o.start_heading = i % 3;
    o.start_alpha = i % 3;
    o.end_heading = (5 * i) % 16;
    o.end_alpha = 2 - i % 3;
    o.dx = 10 - i;
    o.dy = -i;
    o.level = static_cast<int8_t>(i % 2);
    o.status = statuses[i];
    o.ipopt_status = i == 0 ? 0 : -i;
    o.iterations = 17 * i;
    o.objective = i == 0 ? 0.123456789012345 : (i == 2 ? std::numeric_limits<double>::quiet_NaN() : 1e300 * i);
    o.solve_time_s = i == 4 ? std::numeric_limits<double>::quiet_NaN() : 0.25 * i + 1e-7;
    lib.ocps.push_back(o);
  }
  Provenance& p = lib.provenance;
  p.config_text = "lattice:\n  headings: 16\n  alpha: [-0.2117, 0, 0.2117]\nname: \"r\xC3\xA4tt\"\n";
  p.config_sha256 = std::string(64, 'a');
  p.factory_version = "v0.1.0-3-gdeadbee";
  p.ipopt_version = "3.14.11";
  p.hdf5_version = "1.10.8";
  p.eigen_version = "3.4.0";
  p.tbb_version = "";  // empty strings must survive
  p.host = "builder-01";
  p.start_time = "2024-01-02T03:04:05Z";
  p.end_time = "2024-01-02T04:05:06Z";
  p.workers = 8;
  p.solver_options = "tol 1e-8\nmax_iter 3000";
  p.attempted = 6;
  p.solved = 1;
  p.failed = 4;
  p.rejected = 1;
  if (with_heuristic) {
    HeuristicTable h;
    h.radius_cells = 3;
    h.cost_cap_m = 42.5;  // non-zero, so that the round trip compares a stored value
    h.start_heading = {0, 1};
    h.start_alpha = {1, 2};
    const std::size_t W = 7, HA = 16 * 3;
    for (std::size_t i = 0; i < 2 * W * W * HA; ++i) {
      h.cost.push_back(i % 11 == 0 ? std::numeric_limits<float>::infinity() : 0.5f * static_cast<float>(i % 97));
    }
    lib.heuristic = h;
  }
  return lib;
}

namespace {

template <typename T>
bool sameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

template <typename T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

class Diff {
 public:
  template <typename T>
  Diff& field(const std::string& name, const T& a, const T& b) {
    if (out.empty() && !sameBits(a, b)) out = name;
    return *this;
  }
  Diff& text(const std::string& name, const std::string& a, const std::string& b) {
    if (out.empty() && a != b) out = name + ": '" + a + "' vs '" + b + "'";
    return *this;
  }
  std::string out;
};

}  // namespace

std::string firstDifference(const Library& a, const Library& b) {
  Diff d;
  d.field("schema_version", a.schema_version, b.schema_version);
  const auto &va = a.vehicle, &vb = b.vehicle;
  d.text("vehicle.name", va.name, vb.name);
  d.field("geometry.L1", va.geometry.L1, vb.geometry.L1).field("geometry.L2", va.geometry.L2, vb.geometry.L2);
  d.field("geometry.L3", va.geometry.L3, vb.geometry.L3).field("geometry.M1", va.geometry.M1, vb.geometry.M1);
  d.field("limits.beta3_max", va.limits.beta3_max, vb.limits.beta3_max);
  d.field("limits.beta2_max", va.limits.beta2_max, vb.limits.beta2_max);
  d.field("limits.alpha_max", va.limits.alpha_max, vb.limits.alpha_max);
  d.field("limits.alpha_margin", va.limits.alpha_margin, vb.limits.alpha_margin);
  d.field("limits.omega_max", va.limits.omega_max, vb.limits.omega_max);
  d.field("limits.u_max", va.limits.u_max, vb.limits.u_max);
  const model::BodyRect* ra[] = {&va.footprint.trailer, &va.footprint.dolly, &va.footprint.truck};
  const model::BodyRect* rb[] = {&vb.footprint.trailer, &vb.footprint.dolly, &vb.footprint.truck};
  for (int i = 0; i < 3; ++i) {
    d.field("footprint" + std::to_string(i) + ".x_min", ra[i]->x_min, rb[i]->x_min);
    d.field("footprint" + std::to_string(i) + ".x_max", ra[i]->x_max, rb[i]->x_max);
    d.field("footprint" + std::to_string(i) + ".width", ra[i]->width, rb[i]->width);
  }
  const auto &la = a.lattice, &lb = b.lattice;
  d.field("resolution_m", la.resolution_m, lb.resolution_m);
  std::vector<int> hva, hvb;
  for (auto v : la.heading_vectors) hva.insert(hva.end(), {v.x, v.y});
  for (auto v : lb.heading_vectors) hvb.insert(hvb.end(), {v.x, v.y});
  d.field("heading_vectors", hva, hvb).field("heading_angles", la.heading_angles, lb.heading_angles);
  d.field("alpha_e", la.alpha_e, lb.alpha_e).field("beta3e", la.beta3e, lb.beta3e).field("beta2e", la.beta2e, lb.beta2e);
  d.field("backward_factor", a.cost.backward_factor, b.cost.backward_factor);
  d.field("direction_switch_cost", a.cost.direction_switch_cost, b.cost.direction_switch_cost);
  d.field("primitive count", a.primitives.size(), b.primitives.size());
  for (std::size_t i = 0; d.out.empty() && i < a.primitives.size(); ++i) {
    const Primitive &p = a.primitives[i], &q = b.primitives[i];
    const std::string n = "primitive " + std::to_string(i) + ".";
    d.field(n + "start_heading", p.start_heading, q.start_heading).field(n + "start_alpha", p.start_alpha, q.start_alpha);
    d.field(n + "end_heading", p.end_heading, q.end_heading).field(n + "end_alpha", p.end_alpha, q.end_alpha);
    d.field(n + "dx", p.dx, q.dx).field(n + "dy", p.dy, q.dy).field(n + "direction", p.direction, q.direction);
    d.field(n + "level", p.level, q.level).field(n + "T", p.T, q.T).field(n + "length_m", p.length_m, q.length_m);
    d.field(n + "cost", p.cost, q.cost).field(n + "t", p.t, q.t).field(n + "states", p.states, q.states);
    d.field(n + "u", p.u, q.u).field(n + "ocp", p.ocp, q.ocp).field(n + "symmetry", p.symmetry, q.symmetry);
    d.field(n + "verify_pos_err_m", p.verify_pos_err_m, q.verify_pos_err_m);
    d.field(n + "verify_ang_err_rad", p.verify_ang_err_rad, q.verify_ang_err_rad);
    d.field(n + "reduced_away", p.reduced_away, q.reduced_away).field(n + "replaced_by", p.replaced_by, q.replaced_by);
  }
  d.field("ocp count", a.ocps.size(), b.ocps.size());
  for (std::size_t i = 0; d.out.empty() && i < a.ocps.size(); ++i) {
    const OcpRecord &o = a.ocps[i], &r = b.ocps[i];
    const std::string n = "ocp " + std::to_string(i) + ".";
    d.field(n + "start_heading", o.start_heading, r.start_heading).field(n + "start_alpha", o.start_alpha, r.start_alpha);
    d.field(n + "end_heading", o.end_heading, r.end_heading).field(n + "end_alpha", o.end_alpha, r.end_alpha);
    d.field(n + "dx", o.dx, r.dx).field(n + "dy", o.dy, r.dy).field(n + "level", o.level, r.level);
    d.field(n + "status", o.status, r.status).field(n + "ipopt_status", o.ipopt_status, r.ipopt_status);
    d.field(n + "iterations", o.iterations, r.iterations).field(n + "objective", o.objective, r.objective);
    d.field(n + "solve_time_s", o.solve_time_s, r.solve_time_s);
  }
  const Provenance &pa = a.provenance, &pb = b.provenance;
  d.text("config_text", pa.config_text, pb.config_text).text("config_sha256", pa.config_sha256, pb.config_sha256);
  d.text("factory_version", pa.factory_version, pb.factory_version).text("ipopt_version", pa.ipopt_version, pb.ipopt_version);
  d.text("hdf5_version", pa.hdf5_version, pb.hdf5_version).text("eigen_version", pa.eigen_version, pb.eigen_version);
  d.text("tbb_version", pa.tbb_version, pb.tbb_version).text("host", pa.host, pb.host);
  d.text("start_time", pa.start_time, pb.start_time).text("end_time", pa.end_time, pb.end_time);
  d.text("solver_options", pa.solver_options, pb.solver_options).field("workers", pa.workers, pb.workers);
  d.field("attempted", pa.attempted, pb.attempted).field("solved", pa.solved, pb.solved);
  d.field("failed", pa.failed, pb.failed).field("rejected", pa.rejected, pb.rejected);
  d.field("has heuristic", a.heuristic.has_value(), b.heuristic.has_value());
  if (d.out.empty() && a.heuristic) {
    d.field("radius_cells", a.heuristic->radius_cells, b.heuristic->radius_cells);
    d.field("heuristic.cost_cap_m", a.heuristic->cost_cap_m, b.heuristic->cost_cap_m);
    d.field("heuristic.start_heading", a.heuristic->start_heading, b.heuristic->start_heading);
    d.field("heuristic.start_alpha", a.heuristic->start_alpha, b.heuristic->start_alpha);
    // Held or mapped from the file (ReadOptions::heuristic_in_place): the values, wherever they are.
    const auto values = [](const HeuristicTable& h) {
      std::vector<float> v(h.valueCount());
      if (!v.empty()) std::memcpy(v.data(), h.valueBytes(), v.size() * sizeof(float));
      return v;
    };
    d.field("heuristic.cost", values(*a.heuristic), values(*b.heuristic));
  }
  return d.out;
}

std::string scratchDir(const std::string& test_name) {
  // Inside one mkdtemp folder per test process (removed at exit), so two runs at once never share a path.
  static const g2t::testing::TempDir root("g2t_schema_test");
  const std::filesystem::path dir = root / test_name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::vector<char> fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

bool fileExists(const std::string& path) { return std::filesystem::exists(path); }

std::vector<std::string> listDir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

}  // namespace g2t::schema::test
