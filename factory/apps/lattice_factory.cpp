// lattice-factory: builds, inspects, verifies and plots primitive libraries.
//   lattice-factory build CONFIG -o LIB.h5 [-j N]
//   lattice-factory inspect LIB.h5
//   lattice-factory verify LIB.h5
//   lattice-factory plot LIB.h5 --heading-index I --steering-index J -o prims.svg
//   lattice-factory sweep SWEEP.yaml -o DIR [-j N] [--shard K/N]
//   lattice-factory index DIR         (merges the shards' partial indexes into DIR/index.csv, index.json)
//   lattice-factory worker            (internal: one solver process, driven over stdin/stdout)
// Exit codes (also in --help and README.md): 0 done; 1 error (bad input, unreadable or invalid library,
// write failure: a message names the file and the problem); 3 done but incomplete (build:
// OCPs whose worker crashed, or no primitive at all; sweep: failed points); 4 verify found failures;
// 64 usage error (bad or missing arguments).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <thread>
#include <tuple>

#include "g2t/factory/build.hpp"
#include "g2t/factory/config.hpp"
#include "g2t/factory/inspect.hpp"
#include "g2t/factory/library_check.hpp"
#include "g2t/factory/provenance.hpp"
#include "g2t/factory/sweep.hpp"
#include "g2t/factory/worker_protocol.hpp"
#include "g2t/model/thread_count.hpp"
#include "g2t/common/files.hpp"
#include "g2t/schema/library_io.hpp"
#include "g2t/schema/validate.hpp"

namespace {

constexpr int kExitError = 1, kExitIncomplete = 3, kExitVerifyFailed = 4, kExitUsage = 64;
constexpr const char* kExitCodes =
    "Exit codes: 0 done; 1 error (bad input, invalid library, write failure); 3 done but "
    "incomplete (build: crashed OCPs or no primitive; sweep: failed points); 4 verify found failures; 64 usage error.";

/// Library outputs go to regular files (or devices); "-" would mix the HDF5 bytes with the summary.
void checkLibraryOutput(const std::string& out) {
  if (out.empty()) throw std::invalid_argument("-o: the output path is empty");
  if (out == "-") throw std::invalid_argument("-o -: libraries are not written to standard output; give a file name");
}

/// A progress bar on a terminal; a plain line every 10 % otherwise.
class Progress {
 public:
  explicit Progress(bool tty) : tty_(tty) {}
  void operator()(const g2t::factory::BuildProgress& p) {
    const double frac = p.total ? static_cast<double>(p.done) / p.total : 1.0;
    const double eta = p.done ? p.elapsed_s * (p.total - p.done) / p.done : 0.0;
    if (tty_) {
      const int width = 30, filled = static_cast<int>(frac * width);
      std::fprintf(stderr, "\r[%.*s%*s] %d/%d OCPs, %d failed, %.1f s, ETA %.0f s ", filled, "##############################",
                   width - filled, "", p.done, p.total, p.failed, p.elapsed_s, eta);
      if (p.done == p.total) std::fprintf(stderr, "\n");
    } else {
      const int decile = static_cast<int>(frac * 10);
      if (decile > last_decile_ || p.done == p.total) {
        last_decile_ = decile;
        std::fprintf(stderr, "progress: %d/%d OCPs, %d failed, %.1f s elapsed, ETA %.0f s\n", p.done, p.total, p.failed,
                     p.elapsed_s, eta);
      }
    }
  }

 private:
  bool tty_;
  int last_decile_ = -1;
};

int build(const std::string& config_path, const std::string& out, int jobs) {
  const g2t::factory::FactoryConfig config = g2t::factory::loadConfig(config_path);
  g2t::common::removeStaleTemporaries(out);  // left by a killed earlier run
  g2t::factory::BuildOptions opts;
  opts.workers = g2t::model::resolveThreadCount(jobs);
  Progress progress(::isatty(2));
  opts.on_progress = [&](const g2t::factory::BuildProgress& p) { progress(p); };
  g2t::factory::BuildReport report;
  const g2t::schema::Library lib = g2t::factory::buildLibrary(config, opts, &report);
  g2t::schema::writeLibrary(lib, out);
  std::printf("wrote %s: %d primitives (%d after reduction) from %d OCPs (solved %d, infeasible %d, failed %d, timeout %d, "
              "crashed %d, rejected %d) in %.2f s with %d workers (solve %.2f s, reduction %.2f s, heuristic table %.2f s, "
              "%.1f MB, footprint table %.2f s, bound tables %.2f s)\n",
              out.c_str(), report.primitives, report.primitives_kept, report.ocps, report.solved, report.infeasible, report.failed,
              report.timeouts, report.crashed, report.rejected, report.wall_time_s, opts.workers, report.solve_wall_s,
              report.reduction_s, report.heuristic_s, report.heuristic_bytes / 1e6, report.footprints_s, report.bounds_s);
  std::printf("%s\n", report.reduction_summary.c_str());
  // A crashed worker is a fault, not an answer about the OCP: the library is complete only without them.
  if (report.crashed > 0 || report.primitives == 0) {
    std::fprintf(stderr, "lattice-factory: incomplete: %d of %d OCPs crashed their worker, %d primitives%s\n", report.crashed,
                 report.ocps, report.primitives, report.primitives == 0 ? " (none solved: check the config's values)" : "");
    return kExitIncomplete;
  }
  return 0;
}

int verify(const std::string& path) {
  const g2t::factory::LibraryCheckReport report = g2t::factory::checkLibraryFile(path);
  std::cout << g2t::factory::toText(report);
  return report.ok() ? 0 : kExitVerifyFailed;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lattice-factory: motion-primitive libraries for a general 2-trailer truck (Ljungqvist et al.)"};
  app.require_subcommand(1);
  app.footer(kExitCodes);
  app.set_version_flag("--version", "lattice-factory (g2t) " + g2t::factory::factoryVersion());

  std::string config_path, out_path, lib_path, svg_path;
  int jobs = 0, heading = 0, steering = 0;
  auto* b = app.add_subcommand("build", "solve the config's OCPs and write an HDF5 primitive library");
  b->add_option("config", config_path, "factory config (YAML), e.g. configs/paper.yaml")->required()->check(CLI::ExistingFile);
  b->add_option("-o,--output", out_path, "library to write (HDF5); written to a temporary name, renamed when complete")->required();
  b->add_option("-j,--jobs", jobs, "solver processes (default: all cores)")->check(CLI::Range(1, 256));

  auto* in = app.add_subcommand("inspect", "summarise a library: counts per start state and provenance");
  in->add_option("library", lib_path, "library (HDF5)")->required()->check(CLI::ExistingFile);

  auto* ve = app.add_subcommand("verify", "re-check a received library independently: re-simulate every primitive, bounds, "
                                          "symmetry closure, heuristic table, reduction; exit 4 on any failure");
  ve->add_option("library", lib_path, "library (HDF5)")->required()->check(CLI::ExistingFile);

  auto* pl = app.add_subcommand("plot", "SVG of the primitives from one start state (paper Fig. 4)");
  pl->add_option("library", lib_path, "library (HDF5)")->required()->check(CLI::ExistingFile);
  pl->add_option("--heading-index", heading, "start heading index")->required();
  pl->add_option("--steering-index", steering, "start alpha_e index into Phi")->required();
  pl->add_option("-o,--output", svg_path, "SVG to write")->required();

  std::string sweep_path, sweep_out, shard_text, index_dir;
  auto* sw = app.add_subcommand("sweep", "build one library per point of a sweep (fleets, benchmark grids) with an index");
  sw->add_option("sweep", sweep_path, "sweep file (YAML), e.g. configs/sweeps/fleet.yaml")->required()->check(CLI::ExistingFile);
  sw->add_option("-o,--output", sweep_out, "output folder: libraries, index.csv, index.json")->required();
  sw->add_option("-j,--jobs", jobs, "solver processes shared by all points (default: all cores)")->check(CLI::Range(1, 256));
  sw->add_option("--shard", shard_text,
                 "K/N: build only shard K (0 <= K < N) of a deterministic, work-balanced partition; writes "
                 "DIR/index.d/shard-K-of-N.json, merged by `lattice-factory index DIR`");

  auto* ix = app.add_subcommand("index", "merge the partial indexes of a sharded sweep into index.csv / index.json");
  ix->add_option("dir", index_dir, "the sweep's output folder")->required()->check(CLI::ExistingDirectory);

  auto* w = app.add_subcommand("worker", "internal: a solver process reading problems on stdin");
  w->group("");  // hidden

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitUsage;
  }
  try {
    if (*w) return g2t::factory::runWorker(0, 1);
    if (*b) {
      checkLibraryOutput(out_path);
      return build(config_path, out_path, jobs);
    }
    if (*ve) return verify(lib_path);
    if (*sw) {
      if (sweep_out.empty()) throw std::invalid_argument("-o: the output folder is empty");
      g2t::factory::SweepOptions so;
      if (!shard_text.empty()) std::tie(so.shard, so.shards) = g2t::factory::parseShard(shard_text);
      so.workers = g2t::model::resolveThreadCount(jobs);
      const auto t0 = std::chrono::steady_clock::now();
      const auto entries = g2t::factory::runSweep(g2t::factory::loadSweep(sweep_path), sweep_out, so);
      int failed = 0;
      for (const auto& e : entries) failed += e.status == "failed";
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (so.shards == 1) {
        std::printf("sweep: %zu points, %d failed, %.1f s with %d workers; index in %s/index.csv\n", entries.size(), failed,
                    secs, so.workers, sweep_out.c_str());
      } else {
        std::printf("sweep: shard %d of %d: %zu points, %d failed, %.1f s with %d workers; partial index in "
                    "%s/index.d/shard-%d-of-%d.json\n",
                    so.shard, so.shards, entries.size(), failed, secs, so.workers, sweep_out.c_str(), so.shard, so.shards);
      }
      return failed ? kExitIncomplete : 0;
    }
    if (*ix) {
      const auto entries = g2t::factory::mergeSweepIndex(index_dir);
      int failed = 0;
      for (const auto& e : entries) failed += e.status == "failed";
      std::printf("index: %zu points (%d failed) merged into %s/index.csv and index.json\n", entries.size(), failed,
                  index_dir.c_str());
      return 0;
    }
    if (*in) {
      const g2t::schema::Library lib = g2t::schema::readLibrary(lib_path);
      g2t::schema::validateForPlanning(lib, lib_path);  // the planner's rule set: inspect refuses what it refuses
      std::cout << g2t::factory::inspectText(lib);
      return 0;
    }
    if (*pl) {
      if (svg_path.empty()) throw std::invalid_argument("-o: the output path is empty");
      g2t::factory::writePrimitivesSvg(g2t::schema::readLibrary(lib_path, {true, false, false}), heading, steering, svg_path);
      std::printf("wrote %s\n", svg_path.c_str());
      return 0;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lattice-factory: error: %s\n", e.what());
    return kExitError;
  }
  return 0;
}
