#pragma once
/// @file build.hpp
/// The factory pipeline for one config: pose the transitions (targets.hpp), solve the unique canonical
/// OCPs concurrently in worker processes (worker_pool.hpp) under a TBB arena, verify each solution
/// (verify.hpp), map solutions onto every start class and make backward primitives by Theorem 1
/// (assemble.hpp), reduce the set (reduction.hpp, Section IV-B), compute the free-space heuristic table
/// (heuristic_table.hpp), and return the complete Library (schema/library.hpp) with provenance.
///
/// Reproducibility: problems are solved independently from a problem-local initial guess and results are
/// stored by problem index, so the library is the same for every worker count; only /provenance (times,
/// host, worker count, solve times) differs.

#include <functional>
#include <string>

#include "g2t/factory/config.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::factory {

/// Progress of a running build, for a progress bar.
struct BuildProgress {
  int done = 0;       ///< OCPs finished (any status)
  int total = 0;      ///< OCPs to solve
  int failed = 0;     ///< finished without an accepted solution
  double elapsed_s = 0.0;
};

class WorkerPool;

struct BuildOptions {
  int workers = 1;                 ///< solver processes (and TBB arena size)
  std::string worker_executable;   ///< started as `<exe> worker`; empty = this executable
  /// A pool shared with other builds (a sweep); null = the build starts its own pool of `workers`.
  WorkerPool* pool = nullptr;
  /// Called from worker threads (serialise inside if needed) after every finished OCP.
  std::function<void(const BuildProgress&)> on_progress;
};

/// Figures of one build, for the command line and the benchmarks.
struct BuildReport {
  int ocps = 0, solved = 0, infeasible = 0, failed = 0, timeouts = 0, crashed = 0, rejected = 0;
  int primitives = 0;              ///< forward + backward stored
  int primitives_kept = 0;         ///< after the reduction (|P'|)
  double solve_wall_s = 0.0;       ///< posing + solving + assembly
  double reduction_s = 0.0;        ///< primitive reduction
  double heuristic_s = 0.0;        ///< heuristic table (built at the same time as the footprint table)
  double footprints_s = 0.0;       ///< the runtime's swept-footprint table (/footprints), beside the heuristic table
  double bounds_s = 0.0;           ///< the runtime's heuristic bound tables (/bounds)
  std::size_t heuristic_bytes = 0;
  std::string reduction_summary;   ///< |P|, |P'|, per-start ranges
  double wall_time_s = 0.0;
  std::vector<double> solve_times_s;  ///< per OCP, in OCP order
};

/// Runs the pipeline. Throws ConfigError for an invalid config and std::runtime_error if workers cannot
/// be started; individual solver failures are recorded, never thrown.
schema::Library buildLibrary(const FactoryConfig& config, const BuildOptions& options, BuildReport* report = nullptr);

/// The solver options a config implies, one "name value" per line (stored in the provenance).
std::string solverOptionsText(const FactoryConfig& config);

}  // namespace g2t::factory
