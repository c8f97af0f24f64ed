#pragma once
/// @file config.hpp
/// The factory's input: one YAML file (e.g. configs/paper.yaml) describing the vehicle, the lattice
/// (r, Theta, Phi), which primitives to pose, their costs, the reduction factor m and the solver options.
/// Loading validates everything; any problem throws ConfigError naming the file, the key and the reason.
///
/// Units: metres and radians throughout (see each field).

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "g2t/model/vehicle.hpp"

namespace g2t::factory {

/// A bad config: `file`, dotted `key` (e.g. "lattice.headings") and the reason are in what().
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, const std::string& key, const std::string& reason)
      : std::runtime_error(file + ": " + (key.empty() ? std::string() : "key '" + key + "': ") + reason),
        file_(file), key_(key) {}
  const std::string& file() const { return file_; }
  const std::string& key() const { return key_; }

 private:
  std::string file_, key_;
};

/// Upper bounds checked by validate(), so a mistyped value is refused at once instead of running for hours:
/// at most kMaxAlphaValues equilibria (the OCP count grows with their square) and kMaxLevels complexity
/// levels; lengths (turn radii, straight lengths, switch cost) at most kMaxLength_m; a heuristic table of at
/// most kMaxHeuristicRadiusCells lattice cells radius (its size grows with the square: 200 cells on the
/// paper lattice would be ~0.3 GB).
constexpr std::size_t kMaxAlphaValues = 33;
constexpr std::size_t kMaxLevels = 8;
constexpr double kMaxLength_m = 1000.0;
constexpr int kMaxHeuristicRadiusCells = 200;

/// Lattice discretisation (Section III).
struct LatticeConfig {
  double resolution_m = 0.5;  ///< r: grid spacing of (x3, y3)
  int headings = 16;          ///< |Theta|: 4 or a multiple of 8; grid-aligned set (model::gridAlignedHeadings)
  /// Phi, rad, ascending and symmetric about 0 (the grid's reflections map alpha_e to -alpha_e). Given in
  /// the file either directly (`alpha_e: [...]`) or as trailer radii (`trailer_radii_m: [20]` gives
  /// {-a, 0, a} with a from eq. (3) for R3 = 20 m; `straight: false` drops the 0).
  std::vector<double> alpha_e;
};

/// One complexity level of Section IV-A (Fig. 3): how much room a transition gets.
///
/// Final positions come from a reference trailer path (the rule is in targets.hpp and factory/README.md):
/// the trailer's path curvature kappa3 = tan(beta3) / L3 cannot jump, so the reference ramps it linearly
/// from the start equilibrium's curvature to a peak of at most 1 / `turn_radius_m`, holds it, and ramps it
/// to the final equilibrium's curvature, each ramp `curvature_ramp_L3` trailer lengths (L3) long, so that
/// the heading change comes out exactly. Its end, rounded to the grid, is the target. Straight moves
/// between straight equilibria end on the heading's grid line after about `straight_length_m`.
/// Smaller values give tighter manoeuvres that need more steering effort (and fail more often).
struct LevelConfig {
  double turn_radius_m = 20.0;
  double curvature_ramp_L3 = 1.5;
  double straight_length_m = 4.0;
};

/// Which transitions are posed from every start state (Section IV-A).
struct PrimitiveConfig {
  /// Final heading minus start heading, in heading steps (e.g. {0, +-1, +-2, +-4}).
  std::vector<int> heading_changes{0, 1, -1, 2, -2, 4, -4};
  /// Roomiest first. The paper uses three.
  std::vector<LevelConfig> levels{{24.0, 2.0, 8.0}, {18.0, 1.5, 4.0}, {13.0, 1.0, 2.0}};
};

/// Costs g(p) (Section III).
struct CostConfig {
  /// Cost per metre of trailer path driven backward, relative to forward (>= 1 keeps the Euclidean
  /// heuristic admissible). Higher values make the planner prefer forward driving.
  double backward_factor = 1.5;
  /// Added by the planner whenever consecutive primitives change direction, m of equivalent path.
  double direction_switch_cost = 10.0;
};

/// Ipopt and transcription options of the TPBVP (eq. 4).
struct SolverConfig {
  int intervals = 40;            ///< Hermite-Simpson intervals N; more is more accurate and slower
  double time_weight = 0.0;      ///< objective += time_weight * T; 0 is the paper's objective
  /// Ipopt max_iter: the limit that decides when a hopeless problem stops. Feasible lattice problems
  /// converge in 5-40 iterations; each further iteration costs ~3 ms. It is deterministic, so it (not
  /// the time limit) must be the binding limit for the library to be reproducible.
  int max_iterations = 50;
  /// Stall stop window W, iterations (0 = off; ocp::OcpOptions::stall_window): from iteration 2 W on, a
  /// solve still infeasible by more than 1e-3 whose infeasibility has not halved over the last W
  /// iterations stops as failed. Deterministic. Paper: W = 10 stops its 31 hopeless OCPs after 19 instead
  /// of 50 iterations on average, and no OCP that converges (its library is unchanged but for those 31
  /// records' iterations, Ipopt status and objective).
  int stall_iterations = 0;
  double tolerance = 1e-8;       ///< Ipopt tol
  /// Per OCP: Ipopt max_cpu_time, a safety net only; the worker is killed at 2x + 1 s wall. CPU time
  /// depends on machine load, so a limit that binds would make the library depend on the load: keep
  /// it far above the slowest legitimate solve (~0.3 s here at max_iterations = 50).
  double time_limit_s = 10.0;
  /// The solver sees every bound of eq. (4) shrunk by this fraction. Collocation enforces bounds at its
  /// samples only; a solution riding the steering bound overshoots it between samples by up to ~1.5e-3 rad
  /// (measured, N = 40), which verification would reject. 1 % (6e-3 rad on alpha) removes that with margin
  /// and costs a negligible amount of manoeuvrability; 0 gives the exact bounds and more rejections.
  double bound_margin = 0.01;
  /// A converged solution that fails verification is solved once more with this many intervals (0 = no
  /// retry). High-effort primitives need a finer grid to re-integrate within 1e-3; solving all problems
  /// at the finer grid would cost ~1.5x everywhere for the few that need it.
  int retry_intervals = 60;
};

/// Acceptance test of every stored primitive (independent RK4 re-integration of the stored control).
struct VerifyConfig {
  double position_tol_m = 1e-3;
  double angle_tol_rad = 1e-3;
  double step_m = 1e-3;          ///< RK4 step, m of truck travel
};

/// Section IV-B and the heuristic table.
struct ReductionConfig {
  double m = 1.2;                ///< remove p if other primitives make its transition at cost <= m c(p)
  /// Half-width of the heuristic table's square window, m. Inside it A* knows the exact free-space cost
  /// to go; outside only weaker bounds, so the radius decides how many states a search expands when its
  /// manoeuvre happens near the goal. The build time grows with the cost cut-off squared and the window's
  /// area, the size with the area: for the paper library (2 cores) 10 m / cap 120 m: 1 s, 2.3 MB; 20 m /
  /// 160 m: ~1 min, 8.8 MB; 30 m / 200 m: ~2 min, 19.7 MB (open-area expansions 6314 / 2651 / 281).
  /// 10 m stays the default for sweeps and tests; configs/paper.yaml uses 30 m.
  double heuristic_radius_m = 10.0;
  /// Cost cut-off C of the table's Dijkstra, m: entries store min(true cost, C), which stays admissible.
  /// 0 = derived from the radius (2 sqrt(2) x radius). Long primitives (a paper 90-degree turn is ~50 m)
  /// make nearby states expensive to reach, so a radius-derived C clips almost every entry; a larger C
  /// is informative but costs build time (~C^2).
  double heuristic_cost_cap_m = 0.0;
};

/// One complete factory config.
struct FactoryConfig {
  std::string source_path;       ///< the file it was loaded from (empty when built in code)
  std::string name = "paper";
  model::VehicleParams vehicle;
  LatticeConfig lattice;
  PrimitiveConfig primitives;
  CostConfig cost;
  SolverConfig solver;
  VerifyConfig verify;
  ReductionConfig reduction;
};

/// Loads and validates a config file. The vehicle may be given inline or as a path to a vehicle file
/// (relative to the config's folder). Throws ConfigError.
FactoryConfig loadConfig(const std::string& path);

/// Parses config text; `file` names it in errors and resolves relative vehicle paths.
FactoryConfig parseConfig(const std::string& yaml_text, const std::string& file);

/// Loads a vehicle file (configs/vehicles/*.yaml). Throws ConfigError.
model::VehicleParams loadVehicle(const std::string& path);

/// Validates a config built in code; throws ConfigError with file = source_path or "<config>".
void validate(const FactoryConfig& config);

/// The fully resolved config (vehicle inlined, every default written out) as YAML: what the library's
/// provenance stores and hashes. Loading it again gives the same config.
std::string resolvedYaml(const FactoryConfig& config);

}  // namespace g2t::factory
