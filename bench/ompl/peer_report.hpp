#pragma once
/// @file peer_report.hpp
/// The peer benchmark's outputs: one CSV row per (scenario, planner) and the Markdown sections (at a
/// glance: ours / OMPL ratios; ours beside the paper's figures; OMPL). scripts/run_bench.sh puts the
/// Markdown under its own title and machine header (bench/report/make_report.py).

#include <map>
#include <string>
#include <vector>

#include "peer_runs.hpp"

namespace g2t::bench {

struct PeerReport {
  std::string machine;  ///< CPU, cores, load average when the planner runs started
  std::string library_path;
  std::size_t primitives = 0;
  double load_ms = NAN, construct_ms = NAN, table_ms = NAN;  ///< our one-off setup costs
  std::vector<OurRow> ours;
  std::vector<OmplRow> ompl;
  std::vector<std::string> consistency;  ///< peer raster vs runtime checker at start / goal
  double ompl_limit_s = NAN;
  RigOmplOptions ompl_options;
  std::map<std::string, std::string> planner_settings;  ///< name -> plannerSettings()
};

void writeCsv(const std::string& path, const PeerReport& r);
std::string markdown(const PeerReport& r);

}  // namespace g2t::bench
