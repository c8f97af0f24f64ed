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
///
/// Shards (one sweep over many machines, e.g. a Slurm job array, scripts/slurm/): `--shard K/N` builds only
/// the points of shard K (0 <= K < N). The partition (shardAssignment) depends only on the sweep file and
/// the configs it resolves to, so every machine computes the same one; points with equal configs share a
/// shard (the first builds, the others are duplicates of it), and shards are balanced by estimatePointWork
/// (greedy: heaviest point first onto the lightest shard). A shard writes its rows to the partial index
/// `DIR/index.d/shard-K-of-N.json` instead of index.csv; mergeSweepIndex(DIR) (`lattice-factory index
/// DIR`) checks the partial indexes and writes index.csv / index.json. Shards write disjoint files, so
/// several may run at once in one shared directory; each resumes on its own (cached points are skipped).

#include <string>
#include <utility>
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
  int shard = 0;                  ///< build only shard `shard` of `shards` (0 <= shard < shards)
  int shards = 1;                 ///< 1 = the whole sweep, index.csv / index.json written directly
};

/// Parses "K/N" (0 <= K < N, N >= 1) into {K, N}; throws std::invalid_argument naming the text otherwise.
std::pair<int, int> parseShard(const std::string& text);

/// An estimate of a point's build work in units of about 10 us of one core: the canonical OCPs times the
/// collocation intervals (solve) plus the heuristic table's size times the primitives per start (table);
/// calibrated on configs/paper.yaml. Integer arithmetic only, so every machine gets the same figure.
long long estimatePointWork(const FactoryConfig& config);

/// A partition of a sweep's points into shards.
struct ShardPlan {
  std::vector<int> shard_of;     ///< per point, 0..shards-1
  std::vector<long long> work;   ///< per point: estimatePointWork, 0 for duplicates and unresolved configs
};

/// The partition of `spec` into `shards` (>= 1), deterministic (see the file comment). Points whose config
/// does not resolve weigh 0 (they are only reported).
ShardPlan shardAssignment(const SweepSpec& spec, int shards);

/// Runs the sweep (or options.shard of options.shards) into `out_dir` (created if needed). Unsharded:
/// writes `index.csv` and `index.json` there (atomically); sharded: writes the partial index
/// `index.d/shard-K-of-N.json`. Returns the entries of the points built by this call, in point order.
std::vector<SweepEntry> runSweep(const SweepSpec& spec, const std::string& out_dir, const SweepOptions& options);

/// Merges the partial indexes `DIR/index.d/*.json` into `DIR/index.csv` and `DIR/index.json` and returns
/// the rows in point order. Throws std::runtime_error with a message naming the point and the partial
/// indexes when a point is missing or present twice, the partial indexes come from different sweeps, or a
/// library file is absent, unreadable or does not match its content name (its config hash). Writes nothing
/// then.
std::vector<SweepEntry> mergeSweepIndex(const std::string& dir);

}  // namespace g2t::factory
