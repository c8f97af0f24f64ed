// The factory pipeline: pose, solve in worker processes under TBB, verify, assemble. See build.hpp.
#include "g2t/factory/build.hpp"

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <atomic>
#include <chrono>
#include <future>
#include <optional>
#include <utility>
#include <memory>
#include <mutex>
#include <sstream>
#include <tuple>

#include "g2t/factory/assemble.hpp"
#include "g2t/factory/heuristic_table.hpp"
#include "g2t/factory/reduction.hpp"
#include "g2t/factory/provenance.hpp"
#include "g2t/factory/targets.hpp"
#include "g2t/factory/verify.hpp"
#include "g2t/factory/worker_pool.hpp"
#include "g2t/runtime/stored_tables.hpp"

namespace g2t::factory {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kIpoptMaxCpuTimeExceeded = -4;  // Ipopt::Maximum_CpuTime_Exceeded

ocp::OcpOptions ocpOptions(const FactoryConfig& c) {
  ocp::OcpOptions o;
  o.intervals = c.solver.intervals;
  o.time_weight = c.solver.time_weight;
  o.max_iter = c.solver.max_iterations;
  o.stall_window = c.solver.stall_iterations;
  o.tol = c.solver.tolerance;
  o.max_cpu_time_s = c.solver.time_limit_s;
  return o;
}

model::State<double> latticeState(const schema::LatticeInfo& lat, double x, double y, double theta, int alpha) {
  model::State<double> s;
  s << x, y, theta, lat.beta3e[alpha], lat.beta2e[alpha], lat.alpha_e[alpha], 0.0;
  return s;
}

ocp::OcpSpec specOf(const FactoryConfig& c, const schema::LatticeInfo& lat, const Transition& t) {
  ocp::OcpSpec s;
  s.geometry = c.vehicle.geometry;
  // The solver works inside the bounds by solver.bound_margin (see SolverConfig); verification uses the
  // true ones.
  const double keep = 1.0 - c.solver.bound_margin;
  s.limits = c.vehicle.limits;
  s.limits.beta3_max *= keep;
  s.limits.beta2_max *= keep;
  s.limits.alpha_max *= keep;
  s.limits.omega_max *= keep;
  s.limits.u_max *= keep;
  const double th = lat.heading_angles[t.start_heading];
  s.x0 = latticeState(lat, 0.0, 0.0, th, t.start_alpha);
  s.xf = latticeState(lat, t.dx * lat.resolution_m, t.dy * lat.resolution_m, th + headingChange(lat, t.start_heading, t.dk),
                      t.end_alpha);
  return s;
}

struct Solved {
  schema::OcpRecord record;
  ocp::OcpResult result;
  Verification verification;
};

auto primitiveOrder(const schema::Primitive& p) {
  return std::make_tuple(p.start_heading, p.start_alpha, -static_cast<int>(p.direction), p.end_heading, p.end_alpha, p.dx,
                         p.dy, p.level);
}

}  // namespace

std::string solverOptionsText(const FactoryConfig& c) {
  const ocp::OcpOptions o = ocpOptions(c);
  std::ostringstream os;
  os.precision(17);
  os << "transcription hermite-simpson\n"
     << "intervals " << o.intervals << "\n"
     << "time_weight " << o.time_weight << "\n"
     << "T_min " << o.T_min << "\nT_max " << o.T_max << "\n"
     << "tol " << o.tol << "\nconstr_viol_tol " << o.constr_viol_tol << "\n"
     << "acceptable_tol " << o.acceptable_tol << "\nacceptable_constr_viol_tol " << o.acceptable_constr_viol_tol << "\n"
     << "acceptable_iter " << o.acceptable_iter << "\nmax_iter " << o.max_iter << "\n"
     << "stall_window " << o.stall_window << "\n"
     << "max_cpu_time " << o.max_cpu_time_s << "\n"
     << "bound_margin " << c.solver.bound_margin << "\n"
     << "retry_intervals " << c.solver.retry_intervals << "\n"
     << "hessian_approximation exact\nlinear_solver mumps\n"
     << "verify_step_m " << c.verify.step_m << "\nverify_position_tol_m " << c.verify.position_tol_m << "\n"
     << "verify_angle_tol_rad " << c.verify.angle_tol_rad << "\n";
  return os.str();
}

schema::Library buildLibrary(const FactoryConfig& config, const BuildOptions& options, BuildReport* report) {
  validate(config);
  const auto t_start = Clock::now();
  schema::Library lib;
  lib.provenance.start_time = utcNowIso8601();
  lib.vehicle = config.vehicle;
  lib.lattice = makeLattice(config);
  lib.cost.backward_factor = config.cost.backward_factor;
  lib.cost.direction_switch_cost = config.cost.direction_switch_cost;
  const schema::LatticeInfo& lat = lib.lattice;

  const ForwardPlan plan = planForward(config, lat);
  const int n = static_cast<int>(plan.ocps.size());
  std::vector<Solved> solved(n);
  std::unique_ptr<WorkerPool> own_pool;
  if (!options.pool) {
    own_pool = std::make_unique<WorkerPool>(
        options.worker_executable.empty() ? WorkerPool::selfExecutable() : options.worker_executable, options.workers);
  }
  WorkerPool& pool = options.pool ? *options.pool : *own_pool;
  const ocp::OcpOptions opts = ocpOptions(config);
  const double hard_timeout = 2.0 * config.solver.time_limit_s + 1.0;

  std::atomic<int> done{0}, failed{0};
  std::mutex progress_mutex;
  tbb::task_arena arena(options.workers);
  arena.execute([&] {
    tbb::parallel_for(0, n, [&](int i) {
      const Transition& t = plan.ocps[i];
      Solved& s = solved[i];
      s.record.start_heading = t.start_heading;
      s.record.start_alpha = t.start_alpha;
      s.record.end_heading = t.endHeading(lat.headingCount());
      s.record.end_alpha = t.end_alpha;
      s.record.dx = t.dx;
      s.record.dy = t.dy;
      s.record.level = static_cast<int8_t>(t.level);
      const ocp::OcpSpec spec = specOf(config, lat, t);
      ocp::OcpSpec truth = spec;
      truth.limits = config.vehicle.limits;
      SolveOutcome out = pool.solve({spec, opts}, hard_timeout);
      double solve_time = out.wall_time_s;
      if (out.kind == SolveOutcome::Kind::kReturned && out.result.converged) {
        s.verification = verify(truth, out.result, config.verify);
        if (!s.verification.accepted && config.solver.retry_intervals > 0) {
          ocp::OcpOptions finer = opts;
          finer.intervals = config.solver.retry_intervals;
          out = pool.solve({spec, finer}, hard_timeout);
          solve_time += out.wall_time_s;
          if (out.kind == SolveOutcome::Kind::kReturned && out.result.converged) s.verification = verify(truth, out.result, config.verify);
        }
      }
      s.record.solve_time_s = solve_time;
      using K = SolveOutcome::Kind;
      if (out.kind == K::kCrashed) {
        s.record.status = schema::OcpStatus::kCrashed;
      } else if (out.kind == K::kTimeout) {
        s.record.status = schema::OcpStatus::kTimeout;
      } else {
        s.result = out.result;
        s.record.ipopt_status = out.result.ipopt_status;
        s.record.iterations = out.result.iterations;
        s.record.objective = out.result.objective;
        if (out.result.converged) {
          s.record.status = s.verification.accepted ? schema::OcpStatus::kSolved : schema::OcpStatus::kRejected;
          if (!s.verification.accepted && std::getenv("G2T_DEBUG_REJECTIONS")) {
            std::fprintf(stderr, "rejected OCP %d: position error %.3g m, angle error %.3g rad, worst bound %s by %.3g\n", i,
                         s.verification.position_error_m, s.verification.angle_error_rad, s.verification.worst_bound.c_str(),
                         s.verification.worst_bound_excess);
          }
        } else if (out.result.infeasible) {
          s.record.status = schema::OcpStatus::kInfeasible;
        } else if (out.result.ipopt_status == kIpoptMaxCpuTimeExceeded) {
          s.record.status = schema::OcpStatus::kTimeout;
        } else {
          s.record.status = schema::OcpStatus::kFailed;
        }
      }
      if (s.record.status != schema::OcpStatus::kSolved) {
        s.result = {};  // keep memory small; nothing of it is stored
        ++failed;
      }
      const int d = ++done;
      if (options.on_progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.on_progress({d, n, failed.load(), std::chrono::duration<double>(Clock::now() - t_start).count()});
      }
    });
  });

  // Assemble in a fixed order, independent of which worker finished first.
  for (const Solved& s : solved) lib.ocps.push_back(s.record);
  for (const ForwardPlan::Use& u : plan.primitives) {
    const Solved& s = solved[u.ocp];
    if (s.record.status != schema::OcpStatus::kSolved) continue;
    schema::Primitive f = forwardPrimitive(u.transition, s.result, u.symmetry, lat, config.vehicle.geometry);
    f.ocp = u.ocp;
    f.verify_pos_err_m = s.verification.position_error_m;
    f.verify_ang_err_rad = s.verification.angle_error_rad;
    lib.primitives.push_back(backwardPrimitive(f, lat, config.cost.backward_factor));
    lib.primitives.push_back(std::move(f));
  }
  std::sort(lib.primitives.begin(), lib.primitives.end(),
            [](const schema::Primitive& a, const schema::Primitive& b) { return primitiveOrder(a) < primitiveOrder(b); });

  BuildReport r;
  r.solve_wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  const auto t_red = Clock::now();
  const ReductionReport red = reducePrimitives(lib, config.reduction.m, options.workers);
  r.reduction_summary = toString(red);
  r.reduction_s = std::chrono::duration<double>(Clock::now() - t_red).count();
  // The two tables only read the (reduced) primitives, so they are built at once: the footprint table
  // (what the runtime would otherwise build at start-up, schema/README.md /footprints) fills the cores
  // that the heuristic table's last slabs leave idle. Each phase's time is its own (they overlap).
  auto footprints = std::async(std::launch::async, [&]() -> std::pair<std::optional<schema::FootprintTable>, double> {
    const auto t_fp = Clock::now();
    std::optional<schema::FootprintTable> table;
    if (!lib.primitives.empty()) {
      runtime::ContextOptions ctx;
      ctx.footprint.threads = options.workers;
      table = runtime::storedFootprintTable(lib, ctx);
    }
    return {std::move(table), std::chrono::duration<double>(Clock::now() - t_fp).count()};
  });
  const auto t_h = Clock::now();
  std::optional<schema::HeuristicTable> heuristic;
  try {
    if (config.reduction.heuristic_radius_m > 0.0 && !lib.primitives.empty()) {
      heuristic = config.reduction.heuristic_cost_cap_m > 0.0
                      ? buildHeuristicTable(lib, config.reduction.heuristic_radius_m, options.workers,
                                            config.reduction.heuristic_cost_cap_m)
                      : buildHeuristicTable(lib, config.reduction.heuristic_radius_m, options.workers);
      r.heuristic_bytes = heuristicTableBytes(*heuristic);
    }
  } catch (...) {
    footprints.wait();  // it reads lib: let it finish before lib goes away
    throw;
  }
  r.heuristic_s = std::chrono::duration<double>(Clock::now() - t_h).count();
  auto [fp_table, fp_s] = footprints.get();  // rethrows the footprint table's error, if any
  lib.heuristic = std::move(heuristic);
  lib.footprints = std::move(fp_table);
  r.footprints_s = fp_s;
  const auto t_b = Clock::now();
  if (!lib.primitives.empty()) {  // what the runtime would otherwise build at start-up (/bounds)
    runtime::ContextOptions ctx;
    ctx.informed.construction_threads = options.workers;
    lib.bounds = runtime::storedBoundTable(lib, ctx);
  }
  r.bounds_s = std::chrono::duration<double>(Clock::now() - t_b).count();
  r.ocps = n;
  for (const Solved& s : solved) {
    r.solve_times_s.push_back(s.record.solve_time_s);
    switch (s.record.status) {
      case schema::OcpStatus::kSolved: ++r.solved; break;
      case schema::OcpStatus::kInfeasible: ++r.infeasible; break;
      case schema::OcpStatus::kFailed: ++r.failed; break;
      case schema::OcpStatus::kTimeout: ++r.timeouts; break;
      case schema::OcpStatus::kCrashed: ++r.crashed; break;
      case schema::OcpStatus::kRejected: ++r.rejected; break;
    }
  }
  r.primitives = static_cast<int>(lib.primitives.size());
  for (const auto& p : lib.primitives) r.primitives_kept += p.reduced_away ? 0 : 1;
  r.wall_time_s = std::chrono::duration<double>(Clock::now() - t_start).count();

  schema::Provenance& pv = lib.provenance;
  pv.config_text = resolvedYaml(config);
  pv.config_sha256 = sha256Hex(pv.config_text);
  pv.factory_version = factoryVersion();
  pv.ipopt_version = ipoptVersion();
  pv.hdf5_version = hdf5Version();
  pv.eigen_version = eigenVersion();
  pv.tbb_version = tbbVersion();
  pv.host = hostName();
  pv.end_time = utcNowIso8601();
  pv.workers = options.workers;
  pv.solver_options = solverOptionsText(config);
  pv.attempted = n;
  pv.solved = r.solved;
  pv.rejected = r.rejected;
  pv.failed = n - r.solved - r.rejected;
  if (report) *report = r;
  return lib;
}

}  // namespace g2t::factory
