#pragma once
/// @file sweep.hpp
/// Fleet generation and benchmark sweeps: one library per point of a grid of vehicle geometries, heading
/// counts and equilibrium sets, catalogued in an index. A sweep file (configs/sweeps/*.yaml):
///
///     name: fleet
///     base: ../paper.yaml                  # every point starts from this config (relative to the sweep file)
///     vehicles: [../vehicles/a.yaml, ...]  # axes: the cross product of all given axes ...
///     headings: [{count: 8, heading_changes: [0, 1, -1, 2, -2]}, 16]   # a count, or a count with the
///                                          # heading changes (steps) that fit it
///     equilibria: [{alpha_e: [0.0]}, {trailer_radii_m: [20.0]}]
///     points:                              # ... or/and an explicit list (each may set any of the three)
///       - {vehicle: ../vehicles/a.yaml, headings: 32, equilibria: {alpha_e: [0.0]}}
///
/// Library files are named after their content: `<name>-<first 16 hex of the resolved config's SHA-256>.h5`,
/// so two equal points are one file, and a rerun skips every point whose file exists, is a readable
/// library and carries the same config hash. Files are written atomically, so an interrupted sweep
/// resumes where it stopped. A failing point (e.g. an equilibrium that does not exist for a geometry) is
/// reported in the index with its reason; the others go on.

#include <string>
#include <vector>

#include "g2t/factory/config.hpp"

namespace g2t::factory {

/// One point of a sweep, resolved.
struct SweepPoint {
  int index = 0;
  std::string label;          ///< "vehicle=..., headings=..., equilibria=..."
  std::string vehicle_path;   ///< as given (resolved to an absolute path), or empty = base vehicle
  int headings = 0;           ///< 0 = base value
  std::string equilibria_yaml;  ///< flow YAML of the equilibria mapping, or empty = base value
  std::string heading_changes_yaml;  ///< flow YAML list of heading changes (steps), or empty = base value
};

struct SweepSpec {
  std::string source_path;
  std::string name;
  std::string base_path;
  std::vector<SweepPoint> points;
};

/// Loads a sweep file; throws ConfigError naming the file and key (unknown keys, bad types, no points).
SweepSpec loadSweep(const std::string& path);

/// One row of the index.
struct SweepEntry {
  SweepPoint point;
  std::string status;          ///< "built", "cached", "duplicate" (same config as an earlier point), "failed"
  std::string reason;          ///< why it failed
  std::string file;            ///< library file name inside the output folder
  std::string config_sha256;
  std::string vehicle;         ///< vehicle name
  double L1 = 0, L2 = 0, L3 = 0, M1 = 0;
  int headings = 0;
  std::vector<double> alpha_e;
  long long ocps = 0, solved = 0, failed = 0, primitives = 0, primitives_reduced = 0;
  double build_time_s = 0.0;
};

struct SweepOptions {
  int workers = 1;                ///< solver processes shared by all points
  std::string worker_executable;  ///< empty = this executable
  bool verbose = true;            ///< one line per point on stderr
};

/// Runs the sweep into `out_dir` (created if needed) and writes `index.csv` and `index.json` there
/// (atomically). Returns the entries in point order.
std::vector<SweepEntry> runSweep(const SweepSpec& spec, const std::string& out_dir, const SweepOptions& options);

}  // namespace g2t::factory
