// The `inspect` summary. See inspect.hpp.
#include <algorithm>
#include <map>
#include <sstream>

#include "g2t/factory/inspect.hpp"

namespace g2t::factory {

std::string inspectText(const schema::Library& lib) {
  std::ostringstream os;
  int failed = 0;
  std::map<schema::OcpStatus, int> by_status;
  for (const auto& o : lib.ocps) {
    ++by_status[o.status];
    if (o.status != schema::OcpStatus::kSolved) ++failed;
  }
  os << "primitives: " << lib.primitives.size() << "\n";
  os << "failed: " << failed << "\n";
  os << "ocps: " << lib.ocps.size();
  for (const auto& [s, n] : by_status) os << ", " << schema::toString(s) << " " << n;
  os << "\n";
  const auto& lat = lib.lattice;
  os << "lattice: r = " << lat.resolution_m << " m, " << lat.headingCount() << " headings, alpha_e = {";
  for (int a = 0; a < lat.alphaCount(); ++a) os << (a ? ", " : "") << lat.alpha_e[a];
  os << "} rad\n";
  os << "vehicle: " << lib.vehicle.name << " (L1 " << lib.vehicle.geometry.L1 << ", L2 " << lib.vehicle.geometry.L2 << ", L3 "
     << lib.vehicle.geometry.L3 << ", M1 " << lib.vehicle.geometry.M1 << " m)\n";
  os << "cost: backward_factor " << lib.cost.backward_factor << ", direction_switch_cost " << lib.cost.direction_switch_cost << " m\n";
  std::map<std::pair<int, int>, std::pair<int, int>> per_start;  // (heading, alpha) -> (forward, backward)
  int reduced = 0;
  for (const auto& p : lib.primitives) {
    if (p.reduced_away) {
      ++reduced;
      continue;
    }
    auto& c = per_start[{p.start_heading, p.start_alpha}];
    (p.direction == schema::Direction::kForward ? c.first : c.second)++;
  }
  if (reduced > 0) os << "reduced away: " << reduced << "\n";
  int lo = 1 << 30, hi = 0;
  for (const auto& [k, c] : per_start) {
    lo = std::min(lo, c.first + c.second);
    hi = std::max(hi, c.first + c.second);
  }
  os << "per start state: " << (per_start.empty() ? 0 : lo) << " to " << hi << " primitives\n";
  os << "start state (heading, alpha_e index): forward + backward\n";
  for (const auto& [k, c] : per_start) {
    os << "  (" << k.first << ", " << k.second << "): " << c.first << " + " << c.second << "\n";
  }
  const auto& pv = lib.provenance;
  os << "provenance:\n"
     << "  config_sha256: " << pv.config_sha256 << "\n"
     << "  factory_version: " << pv.factory_version << "\n"
     << "  ipopt " << pv.ipopt_version << ", hdf5 " << pv.hdf5_version << ", eigen " << pv.eigen_version << ", tbb "
     << pv.tbb_version << "\n"
     << "  host: " << pv.host << ", workers: " << pv.workers << "\n"
     << "  start: " << pv.start_time << ", end: " << pv.end_time << "\n"
     << "  attempted " << pv.attempted << ", solved " << pv.solved << ", failed " << pv.failed << ", rejected " << pv.rejected << "\n";
  return os.str();
}

}  // namespace g2t::factory
