// Google Benchmark: one OCP solve (eq. 4, Hermite-Simpson N = 40, Ipopt + MUMPS) for typical lattice
// transitions of the paper rig. One solve at a time in this process (MUMPS is not thread-safe).
#include <benchmark/benchmark.h>

#include <cmath>

#include "g2t/factory/ocp/end_states.hpp"
#include "g2t/factory/ocp/ocp.hpp"
#include "g2t/model/equilibrium.hpp"

namespace {
using namespace g2t;

void solveCase(benchmark::State& state, double x, double y, double theta, double alpha_i, double alpha_f) {
  factory::ocp::OcpSpec spec;
  spec.x0 = factory::ocp::equilibriumState(spec.geometry, 0, 0, 0, alpha_i);
  spec.xf = factory::ocp::equilibriumState(spec.geometry, x, y, theta, alpha_f);
  int iterations = 0;
  bool converged = false;
  for (auto _ : state) {
    const factory::ocp::OcpResult r = factory::ocp::solve(spec);
    iterations = r.iterations;
    converged = r.converged;
    benchmark::DoNotOptimize(r.objective);
  }
  state.counters["ipopt_iterations"] = iterations;
  state.counters["converged"] = converged;
}

const double kA = model::steeringForTrailerRadius(model::Geometry{}, 20.0);  // alpha_e for R3 = 20 m

void BM_Straight8m(benchmark::State& s) { solveCase(s, 8, 0, 0, 0, 0); }
void BM_Turn90To20x20(benchmark::State& s) { solveCase(s, 20, 20, M_PI / 2, 0, 0); }
void BM_LaneChange2mIn30m(benchmark::State& s) { solveCase(s, 30, 2, 0, 0, 0); }
void BM_EquilibriumChange0ToA(benchmark::State& s) { solveCase(s, 18, 2, M_PI / 8, 0, kA); }
void BM_InfeasibleLaneChange2mIn20m(benchmark::State& s) { solveCase(s, 20, 2, 0, 0, 0); }
}  // namespace

BENCHMARK(BM_Straight8m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Turn90To20x20)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LaneChange2mIn30m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EquilibriumChange0ToA)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_InfeasibleLaneChange2mIn20m)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
