#pragma once
/// @file library.hpp
/// The in-memory form of one primitive library: what the factory writes and the runtime reads. This is
/// plain data; the HDF5 layout that stores it is documented in schema/README.md and implemented in
/// library_io.hpp (the only code that knows the file format).
///
/// Units: metres, radians; "time" t is the truck's travelled distance (|v| = 1 after time scaling), so
/// T and t are in metres too. Frames: a primitive is position invariant; its trajectory is stored in the
/// frame of its start lattice state translated to the origin, i.e. x3(0) = y3(0) = 0 and theta3(0) is the
/// start heading's angle (the world frame's orientation is kept, only the translation is removed).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "g2t/model/lattice.hpp"
#include "g2t/model/vehicle.hpp"

namespace g2t::schema {

/// Version of the file layout. Readers refuse other major versions.
constexpr int kSchemaVersion = 2;

/// The discrete lattice the primitives connect.
struct LatticeInfo {
  double resolution_m = 0.5;                     ///< grid spacing r
  std::vector<model::GridVec> heading_vectors;   ///< heading k points along this integer vector
  std::vector<double> heading_angles;            ///< rad, atan2 of heading_vectors
  std::vector<double> alpha_e;                   ///< Phi: equilibrium steering angles, rad, ascending
  std::vector<double> beta3e;                    ///< equilibrium trailer-dolly angle per alpha_e, rad
  std::vector<double> beta2e;                    ///< equilibrium dolly-truck angle per alpha_e, rad
  int headingCount() const { return static_cast<int>(heading_vectors.size()); }
  /// The headings as a model::HeadingSet (for nearest() and the grid symmetries).
  model::HeadingSet headingSet() const { return {heading_vectors, heading_angles}; }
  int alphaCount() const { return static_cast<int>(alpha_e.size()); }
};

/// What a planner adds up. A primitive's cost is stored in it; the switch cost is added by the planner.
struct CostParams {
  double backward_factor = 1.0;         ///< cost per metre of trailer path driven backward / forward
  double direction_switch_cost = 0.0;   ///< added between consecutive primitives of opposite direction, m
};

/// Direction of travel of a primitive (the sign of v).
enum class Direction : int8_t { kBackward = -1, kForward = 1 };

/// One motion primitive between two equilibrium lattice states.
struct Primitive {
  int32_t start_heading = 0;   ///< index into LatticeInfo::heading_angles
  int32_t start_alpha = 0;     ///< index into LatticeInfo::alpha_e
  int32_t end_heading = 0;
  int32_t end_alpha = 0;
  int32_t dx = 0;              ///< end position minus start position, grid cells
  int32_t dy = 0;
  Direction direction = Direction::kForward;
  int8_t level = 0;            ///< complexity level, 0 = the roomiest
  double T = 0.0;              ///< duration, m of truck travel
  double length_m = 0.0;       ///< trailer rear-axle path length
  double cost = 0.0;           ///< g(p) = length_m, times backward_factor when backward
  /// Trajectory on the solver's grid: n samples of t (m), 7 states per sample (row-major: x3, y3, theta3,
  /// beta3, beta2, alpha, omega) and the control u (rad/m^2). Sample 0 is the start state.
  std::vector<double> t;
  std::vector<double> states;
  std::vector<double> u;
  int32_t ocp = -1;            ///< index into Library::ocps of the problem it was made from
  int8_t symmetry = 0;         ///< index into model::gridSymmetries() mapping that problem's solution here
  double verify_pos_err_m = 0.0;    ///< end error after independent re-integration, m
  double verify_ang_err_rad = 0.0;  ///< largest end angle error after re-integration, rad
  bool reduced_away = false;   ///< removed by the reduction of Section IV-B (kept for traceability)
  /// Only for reduced_away primitives (else empty): indices into Library::primitives of the sequence of
  /// kept primitives that makes the same transition (chained from this start to this end, first and last
  /// of this direction) at a cost <= m * cost. Empty for a reduced primitive = no record (older files).
  std::vector<int32_t> replaced_by;

  std::size_t samples() const { return t.size(); }
  double state(std::size_t i, int k) const { return states[i * 7 + static_cast<std::size_t>(k)]; }
};

/// Solver outcome of one optimal-control problem (a forward TPBVP between canonical lattice states).
enum class OcpStatus : int8_t {
  kSolved = 0,       ///< Ipopt converged and the solution passed verification
  kInfeasible = 1,   ///< Ipopt reported local infeasibility
  kFailed = 2,       ///< any other Ipopt failure (iteration limit, restoration failure, ...)
  kTimeout = 3,      ///< exceeded the per-problem time limit
  kCrashed = 4,      ///< the worker process died while solving
  kRejected = 5,     ///< converged but failed independent verification
};

inline const char* toString(OcpStatus s) {
  switch (s) {
    case OcpStatus::kSolved: return "solved";
    case OcpStatus::kInfeasible: return "infeasible";
    case OcpStatus::kFailed: return "failed";
    case OcpStatus::kTimeout: return "timeout";
    case OcpStatus::kCrashed: return "crashed";
    case OcpStatus::kRejected: return "rejected";
  }
  return "unknown";
}

/// One attempted optimal-control problem, solved or not. Its start is a canonical lattice state.
struct OcpRecord {
  int32_t start_heading = 0, start_alpha = 0, end_heading = 0, end_alpha = 0;
  int32_t dx = 0, dy = 0;      ///< target displacement, grid cells
  int8_t level = 0;
  OcpStatus status = OcpStatus::kFailed;
  int32_t ipopt_status = 0;    ///< Ipopt's ApplicationReturnStatus
  int32_t iterations = 0;
  double objective = 0.0;      ///< integral of 10 omega^2 + u^2 (plus any configured time weight)
  double solve_time_s = 0.0;   ///< wall time; stored under /provenance (not reproducible)
};

/// Where a library came from. Everything that differs between two runs of the same config (times, host,
/// worker count) lives here and only here.
struct Provenance {
  std::string config_text;      ///< the full resolved config, YAML
  std::string config_sha256;    ///< hex SHA-256 of config_text
  std::string factory_version;  ///< git describe of the factory
  std::string ipopt_version, hdf5_version, eigen_version, tbb_version;
  std::string host;
  std::string start_time, end_time;  ///< ISO 8601 UTC
  int32_t workers = 1;
  std::string solver_options;   ///< the Ipopt options used, one "name value" per line
  int64_t attempted = 0, solved = 0, failed = 0, rejected = 0;
};

/// float32 values mapped read-only from a library file (HeuristicTable::mapped). The mapping lives as long
/// as this object; its pages are the file's (page cache), so only pages read become resident. The values
/// lie where the file has them, not necessarily aligned to a float: read them with operator[] or memcpy.
/// The file must not be truncated or rewritten in place meanwhile (a read past a truncated end faults);
/// files replaced by rename, as the factory writes them, are safe. Thread safe: read-only.
class MappedFloats {
 public:
  virtual ~MappedFloats() = default;
  /// size() native float32 values, packed.
  const unsigned char* bytes() const { return bytes_; }
  std::size_t size() const { return size_; }
  float operator[](std::size_t i) const {
    float v;
    std::memcpy(&v, bytes_ + i * sizeof(float), sizeof v);
    return v;
  }
  /// Copies values [first, first + count) (within size()) into `out` from the file itself, not through
  /// the mapping, so that none of its pages becomes resident: for a caller that reads every value once
  /// (validation). False when the file cannot be read.
  virtual bool copy(std::size_t first, std::size_t count, float* out) const = 0;

 protected:
  MappedFloats(const unsigned char* bytes, std::size_t size) : bytes_(bytes), size_(size) {}
  const unsigned char* bytes_;
  std::size_t size_;
};

/// Free-space cost-to-go table (HLUT, filled by the factory's reduction step; optional).
struct HeuristicTable {
  int32_t radius_cells = 0;   ///< table covers |dx|, |dy| <= radius_cells
  /// Cost cut-off C of the Dijkstra that filled the table, m: entries hold min(true cost, C). 0 = unknown.
  double cost_cap_m = 0.0;
  /// Canonical start states the table is stored for (heading index, alpha index), one slab each.
  std::vector<int32_t> start_heading, start_alpha;
  /// cost[slab][end_heading * A + end_alpha][(dy + R) * W + (dx + R)], W = 2R + 1, A = alpha count
  /// (index() below); infinity where unreachable within the radius (the factory stores min(true cost,
  /// cost_cap_m), never infinity). float to halve the size. End state outermost and the displacement
  /// innermost because a search asks for one goal from many nearby starts: its look-ups stay in a few
  /// W x W planes instead of touching a new cache line each. Empty when the values are mapped from the
  /// file (`mapped`); read them through value() / valueBytes() / valueCount().
  std::vector<float> cost;
  /// Set when readLibrary mapped the values read-only from the file instead of copying them
  /// (ReadOptions::heuristic_in_place); shared by copies of the table. Null otherwise.
  std::shared_ptr<const MappedFloats> mapped;

  /// Value i in the layout of `cost`, held or mapped.
  float value(std::size_t i) const { return mapped ? (*mapped)[i] : cost[i]; }
  std::size_t valueCount() const { return mapped ? mapped->size() : cost.size(); }
  /// Copies values [first, first + count) into `out` (a mapped table: from the file, leaving the mapping
  /// untouched; MappedFloats::copy). False when the file cannot be read.
  bool copyValues(std::size_t first, std::size_t count, float* out) const {
    if (mapped) return mapped->copy(first, count, out);
    std::memcpy(out, cost.data() + first, count * sizeof(float));
    return true;
  }
  /// The values as packed native float32 bytes (not necessarily aligned to a float when mapped): for code
  /// that reads many of them (with memcpy).
  const unsigned char* valueBytes() const {
    return mapped ? mapped->bytes() : reinterpret_cast<const unsigned char*>(cost.data());
  }

  /// Flat index into `cost` of (slab, end state end_heading * A + end_alpha, displacement (dx, dy)
  /// cells, |dx|, |dy| <= radius_cells). `end_states` = H * A. Not range-checked (hot path).
  std::size_t index(std::size_t slab, std::size_t end_state, std::size_t end_states, int32_t dx, int32_t dy) const {
    const std::size_t W = 2 * static_cast<std::size_t>(radius_cells) + 1;
    return ((slab * end_states + end_state) * W + static_cast<std::size_t>(dy + radius_cells)) * W +
           static_cast<std::size_t>(dx + radius_cells);
  }
};

/// One row run of a stored swept footprint: the cells dx_begin <= dx < dx_end of row dy, offsets in map
/// cells from the cell of the motion's start lattice point (runtime/internal/g2t/runtime/swept_footprint.hpp).
struct FootprintRun {
  int16_t dy = 0;
  int16_t dx_begin = 0;
  int16_t dx_end = 0;
};

/// One B x B tile of a footprint: its cells are the runs [run_begin, run_begin + run_count) clipped to
/// columns dx_begin <= dx < dx_begin + B, all within squared distance r2 (cells^2) of the centre (cx, cy).
struct FootprintBlock {
  int16_t cx = 0, cy = 0;
  int32_t r2 = 0;
  uint32_t run_begin = 0;
  uint16_t run_count = 0;
  int16_t dx_begin = 0;
};

/// Extent of a footprint, map cells (inclusive).
struct CellBox {
  int32_t min_dx = 0, max_dx = 0, min_dy = 0, max_dy = 0;
};

/// A swept-footprint table the runtime would otherwise rasterise at start-up (runtime::SweptFootprints
/// for one map resolution with a lattice point on a cell corner), precomputed by the factory; optional.
/// The runtime uses it when `version` and `key` are those it computes for its own primitive set and
/// options, and builds its own table otherwise. Footprint f (motion m, or standing start s after all
/// motions) has runs [run_offset[f], run_offset[f + 1]) and blocks [block_offset[f], block_offset[f + 1]).
struct FootprintTable {
  int32_t version = 0;            ///< the runtime's table layout version it was written with
  uint64_t key = 0;               ///< hash of every input of the table (runtime::footprintTableKey)
  double map_resolution_m = 0.0;  ///< cell size c the table is for
  int32_t block_cells = 0;        ///< B
  uint64_t total_cells = 0;       ///< cells represented (all footprints)
  uint64_t reused_motions = 0;    ///< motions mapped from a symmetric one rather than rasterised
  std::vector<FootprintRun> runs;
  std::vector<FootprintBlock> blocks;
  std::vector<uint32_t> run_offset, block_offset;  ///< [motions + starts + 1] each
  std::vector<CellBox> box;                        ///< [motions + starts]
  std::size_t footprints() const { return box.size(); }
};

/// The heuristic's per-library bound tables a runtime::PlanningContext would otherwise compute at start-up
/// (runtime/README.md, "Why the heuristic is admissible", items 1, 3 and 5), precomputed by the factory;
/// optional. Used when `version` and `key` are those the runtime computes for its primitive set and
/// options, else rebuilt. S = headings x alphas start classes, K directions, P the lateral offset cap.
struct BoundTable {
  int32_t version = 0;             ///< the runtime's bound-table layout version it was written with
  uint64_t key = 0;                ///< hash of every input of the tables (runtime::boundTableKey)
  double heading_rate = 0.0;       ///< kappa_max, rad per m of trailer path (runtime::maxHeadingRate)
  int32_t directions = 0;          ///< K (0: no directional table)
  int32_t lateral_offset_cells = 0;  ///< P (0: no lateral table)
  int32_t lateral_tables = 0;      ///< 1 (rotation-symmetric primitive set) or 4; 0 without a lateral table
  std::vector<float> directional;  ///< [S][3 last][S][3 arrival][K], m
  std::vector<float> lateral;      ///< [table][S][3 last][S][2P + 1], m
};

struct Library;

/// Trajectory samples read from the library's file when first needed (a Library read with
/// ReadOptions::samples_on_demand), so that a planner does not hold the samples of every primitive.
/// Thread-safe: any number of threads may ask at once (reads are serialised, HDF5 is not thread-safe).
class TrajectorySource {
 public:
  virtual ~TrajectorySource() = default;
  /// Primitive `i` of `lib` (the Library this source belongs to) with its trajectory: read, checked as
  /// validateForPlanning checks it, and kept on first use; the reference stays valid while the source
  /// lives. Throws FormatError (file gone, damaged rows, failed check) and std::out_of_range.
  virtual const Primitive& primitive(const Library& lib, std::size_t i) const = 0;
  /// Reads (in file order, in batches) and keeps the samples of every primitive not held yet: for a
  /// caller about to visit all of them (a footprint table or bound built at start-up). Same errors.
  virtual void holdAll(const Library& lib) const = 0;
  /// Samples of primitive `i` (from /primitives/traj_offset, no read).
  virtual std::size_t samples(std::size_t i) const = 0;
  /// Primitives whose samples are held now.
  virtual std::size_t held() const = 0;
};

/// One complete primitive library.
struct Library {
  int32_t schema_version = kSchemaVersion;
  model::VehicleParams vehicle;
  LatticeInfo lattice;
  CostParams cost;
  std::vector<Primitive> primitives;
  std::vector<OcpRecord> ocps;
  Provenance provenance;
  std::optional<HeuristicTable> heuristic;
  std::optional<FootprintTable> footprints;  ///< optional precomputed runtime table (/footprints)
  std::optional<BoundTable> bounds;          ///< optional precomputed heuristic bounds (/bounds)
  /// Set when the primitives' t / states / u were not loaded but are read on demand (then empty in
  /// `primitives`; use withSamples()). Shared by copies of the Library.
  std::shared_ptr<const TrajectorySource> samples_on_demand;
};

/// Primitive `i` with its trajectory: lib.primitives[i] when the samples are in memory, else
/// lib.samples_on_demand's copy (read on first use; see TrajectorySource). Throws std::out_of_range for a
/// bad index, FormatError when an on-demand read fails.
const Primitive& withSamples(const Library& lib, std::size_t i);
/// For code about to read the samples of every primitive: TrajectorySource::holdAll when they are read on
/// demand, else nothing.
void holdAllSamples(const Library& lib);
/// Samples of primitive `i`, without reading them.
std::size_t sampleCount(const Library& lib, std::size_t i);

}  // namespace g2t::schema
