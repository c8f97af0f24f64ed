#include "g2t/runtime/swept_footprint.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "footprint_blocks.hpp"
#include "key_hash.hpp"
#include "parallel_for.hpp"
#include "footprint_raster.hpp"
#include "footprint_symmetry.hpp"
#include "g2t/model/thread_count.hpp"

namespace g2t::runtime {

namespace {

/// Per-sample tolerance (m, rad) within which a motion counts as another's symmetric image.
constexpr double kSymmetryTolerance = 1e-9;

double cellPhase(double origin_m, double resolution_m) {
  const double c = -origin_m / resolution_m;
  double f = c - std::floor(c);
  if (f > 1.0 - 1e-9 || f < 1e-9) f = 0.0;
  return f;
}

template <typename T>
std::size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

}  // namespace

SweptFootprints::SweptFootprints(const PrimitiveSet& set, double map_resolution_m, double map_origin_x_m,
                                 double map_origin_y_m, const SweptFootprintOptions& options)
    : set_(&set), map_resolution_(map_resolution_m) {
  if (!(std::isfinite(map_resolution_m) && map_resolution_m > 0.0)) {
    throw std::invalid_argument("swept footprint: map resolution " + std::to_string(map_resolution_m) +
                                " m must be positive");
  }
  if (!std::isfinite(map_origin_x_m) || !std::isfinite(map_origin_y_m)) {
    throw std::invalid_argument("swept footprint: map origin (" + std::to_string(map_origin_x_m) + ", " +
                                std::to_string(map_origin_y_m) + ") is not finite");
  }
  if (!(std::isfinite(options.max_point_step_cells) && options.max_point_step_cells > 0.0 &&
        options.max_point_step_cells <= 1.0)) {
    throw std::invalid_argument("swept footprint: max_point_step_cells = " +
                                std::to_string(options.max_point_step_cells) + " must be in (0, 1]");
  }
  if (options.block_cells < 1 || options.block_cells > 64) {
    throw std::invalid_argument("swept footprint: block_cells = " + std::to_string(options.block_cells) +
                                " must be in [1, 64]");
  }
  if (!(std::isfinite(options.margin_m) && options.margin_m >= 0.0 && options.margin_m <= 10.0)) {
    throw std::invalid_argument("swept footprint: margin_m = " + std::to_string(options.margin_m) +
                                " must be in [0, 10] m");
  }
  if (options.threads < 0) {
    throw std::invalid_argument("swept footprint: threads = " + std::to_string(options.threads) +
                                " must be >= 0 (0: all cores)");
  }
  const double ratio = set.lattice().resolution_m / map_resolution_m;
  const double k = std::round(ratio);
  if (k < 1.0 || std::abs(ratio - k) > 1e-6 * ratio) {
    std::ostringstream os;
    os << "swept footprint: map resolution " << map_resolution_m << " m does not divide the lattice resolution "
       << set.lattice().resolution_m << " m (ratio " << ratio
       << "); primitives are only position invariant on the map when the ratio is a positive integer";
    throw std::invalid_argument(os.str());
  }
  k_ = static_cast<int>(k);
  phase_x_ = cellPhase(map_origin_x_m, map_resolution_m);
  phase_y_ = cellPhase(map_origin_y_m, map_resolution_m);
  build(options);
}

SweptFootprints::SweptFootprints(const PrimitiveSet& set, const OccupancyGrid& grid,
                                 const SweptFootprintOptions& options)
    : SweptFootprints(set, grid.resolution(), grid.originX(), grid.originY(), options) {}

void SweptFootprints::build(const SweptFootprintOptions& options) {
  const schema::Library& lib = set_->library();
  schema::holdAllSamples(lib);  // every motion's samples are rasterised
  const auto& motions = set_->motions();
  // The safety margin: every body rectangle grown by margin_m on every side, standing and moving.
  model::VehicleParams vehicle = lib.vehicle;
  for (model::BodyRect* r : {&vehicle.footprint.trailer, &vehicle.footprint.dolly, &vehicle.footprint.truck}) {
    *r = {r->x_min - options.margin_m, r->x_max + options.margin_m, r->width + 2 * options.margin_m};
  }
  own_.version = kFootprintTableVersion;
  own_.map_resolution_m = map_resolution_;
  own_.block_cells = options.block_cells;
  const int block_cells = options.block_cells;
  motions_ = motions.size();
  const int threads = std::min(model::resolveThreadCount(options.threads), 64);

  // Which motions are mapped from a symmetric one (only with the lattice point on a cell corner).
  std::vector<detail::MotionSource> source(motions.size());
  if (options.reuse_symmetries && phase_x_ == 0.0 && phase_y_ == 0.0) {
    source = detail::findSymmetricSources(*set_, kSymmetryTolerance);
  }
  own_.reused_motions = static_cast<uint64_t>(
      std::count_if(source.begin(), source.end(), [](const detail::MotionSource& s) { return s.motion >= 0; }));
  double margin = 0.0;
  if (own_.reused_motions > 0) {
    const detail::FootprintRasterizer probe(vehicle, map_resolution_, phase_x_, phase_y_,
                                            options.max_point_step_cells, 0.0);
    margin = detail::symmetryMargin(vehicle.geometry, probe.cornerRadii(), kSymmetryTolerance);
  }
  auto rasterizer = [&] {
    return detail::FootprintRasterizer(vehicle, map_resolution_, phase_x_, phase_y_, options.max_point_step_cells,
                                       margin);
  };

  // Motions are independent: each is rasterised (or mapped) into its own shape, merged in motion order
  // afterwards, so the table is identical for any thread count.
  std::vector<detail::FootprintShape> shapes(motions.size());
  std::vector<uint32_t> rasterised, mapped;
  for (uint32_t m = 0; m < motions.size(); ++m) (source[m].motion < 0 ? rasterised : mapped).push_back(m);
  detail::parallelFor(rasterised.size(), threads, [&] {
    return [&, raster = rasterizer(), rows = detail::RowSpans()](std::size_t i) mutable {
      const uint32_t m = rasterised[i];
      raster.motion(schema::withSamples(lib, static_cast<std::size_t>(motions[m].primitive)), rows, shapes[m].runs);
    };
  });
  const auto syms = model::gridSymmetries();
  detail::parallelFor(mapped.size(), threads, [&] {
    return [&, rows = detail::RowSpans()](std::size_t i) mutable {
      const uint32_t m = mapped[i];
      const std::vector<FootprintRun>& from = shapes[source[m].motion].runs;
      detail::mapRuns(from.data(), from.data() + from.size(), syms[source[m].symmetry], rows, shapes[m].runs);
    };
  });
  detail::parallelFor(motions.size(), threads, [&] {
    return [&](std::size_t m) { detail::buildBlocks(shapes[m], block_cells); };
  });

  // Standing rigs: few, rasterised here.
  const int starts = set_->headingCount() * set_->alphaCount();
  std::vector<detail::FootprintShape> states(static_cast<std::size_t>(starts));
  {
    detail::FootprintRasterizer raster = rasterizer();
    detail::RowSpans rows;
    for (int hd = 0; hd < set_->headingCount(); ++hd) {
      for (int a = 0; a < set_->alphaCount(); ++a) {
        model::Pose<double> q;
        q << 0.0, 0.0, lib.lattice.heading_angles[hd], lib.lattice.beta3e[a], lib.lattice.beta2e[a];
        detail::FootprintShape& s = states[static_cast<std::size_t>(set_->startIndex(hd, a))];
        raster.standing(q, rows, s.runs);
        detail::buildBlocks(s, block_cells);
      }
    }
  }

  std::size_t run_total = 0, block_total = 0;
  for (const auto* list : {&shapes, &states}) {
    for (const detail::FootprintShape& s : *list) {
      run_total += s.runs.size();
      block_total += s.blocks.size();
    }
  }
  if (run_total > UINT32_MAX || block_total > UINT32_MAX) {
    throw std::invalid_argument("swept footprint: " + std::to_string(run_total) + " runs / " +
                                std::to_string(block_total) + " blocks exceed the table's 32-bit indices");
  }
  std::vector<FootprintRun>& runs = own_.runs;
  std::vector<FootprintBlock>& blocks = own_.blocks;
  runs.reserve(run_total);
  blocks.reserve(block_total);
  const std::size_t footprints = shapes.size() + states.size();
  own_.run_offset.assign(footprints + 1, 0);
  own_.block_offset.assign(footprints + 1, 0);
  own_.box.resize(footprints);
  own_.total_cells = 0;
  std::size_t f = 0;
  for (auto* list : {&shapes, &states}) {
    for (detail::FootprintShape& s : *list) {
      const uint32_t base = static_cast<uint32_t>(runs.size());
      own_.run_offset[f] = base;
      own_.block_offset[f] = static_cast<uint32_t>(blocks.size());
      for (FootprintBlock b : s.blocks) {
        b.run_begin += base;
        blocks.push_back(b);
      }
      runs.insert(runs.end(), s.runs.begin(), s.runs.end());
      own_.box[f] = s.box;
      own_.total_cells += s.cells;
      ++f;
      own_.run_offset[f] = static_cast<uint32_t>(runs.size());
      own_.block_offset[f] = static_cast<uint32_t>(blocks.size());
      std::vector<FootprintRun>().swap(s.runs);  // free as we go
      std::vector<FootprintBlock>().swap(s.blocks);
    }
  }
}

bool SweptFootprints::compatibleWith(const OccupancyGrid& grid) const {
  return std::abs(grid.resolution() - map_resolution_) <= 1e-9 * map_resolution_ &&
         std::abs(cellPhase(grid.originX(), grid.resolution()) - phase_x_) < 1e-6 &&
         std::abs(cellPhase(grid.originY(), grid.resolution()) - phase_y_) < 1e-6;
}

int32_t SweptFootprints::cellX(int32_t lattice_x, const OccupancyGrid& grid) const {
  return lattice_x * k_ + static_cast<int32_t>(std::llround(-grid.originX() / map_resolution_ - phase_x_));
}
int32_t SweptFootprints::cellY(int32_t lattice_y, const OccupancyGrid& grid) const {
  return lattice_y * k_ + static_cast<int32_t>(std::llround(-grid.originY() / map_resolution_ - phase_y_));
}

std::size_t SweptFootprints::stateIndex(int heading, int alpha) const {
  if (heading < 0 || heading >= set_->headingCount() || alpha < 0 || alpha >= set_->alphaCount()) {
    throw std::out_of_range("swept footprint: (heading " + std::to_string(heading) + ", alpha " +
                            std::to_string(alpha) + ") outside the lattice");
  }
  return motions_ + static_cast<std::size_t>(set_->startIndex(heading, alpha));
}
const FootprintRun* SweptFootprints::stateRunsBegin(int heading, int alpha) const {
  return t_->runs.data() + t_->run_offset[stateIndex(heading, alpha)];
}
const FootprintRun* SweptFootprints::stateRunsEnd(int heading, int alpha) const {
  return t_->runs.data() + t_->run_offset[stateIndex(heading, alpha) + 1];
}
const FootprintBlock* SweptFootprints::stateBlocksBegin(int heading, int alpha) const {
  return t_->blocks.data() + t_->block_offset[stateIndex(heading, alpha)];
}
const FootprintBlock* SweptFootprints::stateBlocksEnd(int heading, int alpha) const {
  return t_->blocks.data() + t_->block_offset[stateIndex(heading, alpha) + 1];
}
const CellBox& SweptFootprints::stateBox(int heading, int alpha) const { return t_->box[stateIndex(heading, alpha)]; }

std::size_t SweptFootprints::memoryBytes() const {
  return bytes(own_.runs) + bytes(own_.blocks) + bytes(own_.run_offset) + bytes(own_.block_offset) + bytes(own_.box);
}

SweptFootprints::SweptFootprints(const PrimitiveSet& set, const schema::FootprintTable& stored)
    : set_(&set), map_resolution_(stored.map_resolution_m), motions_(set.motions().size()), t_(&stored) {
  const double ratio = set.lattice().resolution_m / stored.map_resolution_m;
  const double k = std::round(ratio);
  const std::size_t footprints = motions_ + static_cast<std::size_t>(set.headingCount()) * set.alphaCount();
  if (stored.version != kFootprintTableVersion || !(k >= 1.0 && std::abs(ratio - k) <= 1e-6 * ratio) ||
      stored.footprints() != footprints || stored.run_offset.size() != footprints + 1 ||
      stored.block_offset.size() != footprints + 1) {
    throw std::invalid_argument("swept footprint: the stored table (version " + std::to_string(stored.version) +
                                ", " + std::to_string(stored.footprints()) + " footprints at " +
                                std::to_string(stored.map_resolution_m) + " m) does not fit this primitive set (" +
                                std::to_string(footprints) + " footprints, version " +
                                std::to_string(kFootprintTableVersion) + ")");
  }
  k_ = static_cast<int>(k);
}

schema::FootprintTable SweptFootprints::toStored(uint64_t key) const {
  schema::FootprintTable t = *t_;
  t.key = key;
  return t;
}

namespace {

/// v's two's-complement bits (sign-extended), for shifting.
uint64_t u64(int64_t v) { return static_cast<uint64_t>(v); }

}  // namespace

std::unique_ptr<const SweptFootprints> footprintTableFor(const PrimitiveSet& set, double map_resolution_m,
                                                         const SweptFootprintOptions& options) {
  const std::optional<schema::FootprintTable>& stored = set.library().footprints;
  if (stored && stored->version == kFootprintTableVersion && stored->map_resolution_m == map_resolution_m &&
      stored->key == footprintTableKey(set, map_resolution_m, options)) {
    return std::make_unique<const SweptFootprints>(set, *stored);
  }
  return std::make_unique<const SweptFootprints>(set, map_resolution_m, 0.0, 0.0, options);
}

uint64_t footprintTableKey(const PrimitiveSet& set, double map_resolution_m, const SweptFootprintOptions& options) {
  detail::KeyHash h(0x6a09e667f3bcc909ull);
  h.addInt(kFootprintTableVersion);
  h.add(map_resolution_m);
  h.add(options.max_point_step_cells);
  h.addInt(options.block_cells);
  h.add(options.margin_m);
  h.addInt(options.reuse_symmetries ? 1 : 0);
  const schema::Library& lib = set.library();
  const model::VehicleParams& v = lib.vehicle;
  for (double x : {v.geometry.L1, v.geometry.L2, v.geometry.L3, v.geometry.M1}) h.add(x);
  for (const model::BodyRect* r : {&v.footprint.trailer, &v.footprint.dolly, &v.footprint.truck}) {
    h.add(r->x_min);
    h.add(r->x_max);
    h.add(r->width);
  }
  const schema::LatticeInfo& l = lib.lattice;
  h.add(l.resolution_m);
  for (const model::GridVec& g : l.heading_vectors) {
    h.addInt(g.x);
    h.addInt(g.y);
  }
  for (const auto* col : {&l.heading_angles, &l.alpha_e, &l.beta3e, &l.beta2e}) {
    h.addInt(static_cast<int64_t>(col->size()));
    for (double x : *col) h.add(x);
  }
  h.addInt(static_cast<int64_t>(set.motions().size()));
  for (const Motion& m : set.motions()) {
    h.addInt(m.primitive);
    // Shifted as unsigned (a left shift of a negative signed value is undefined before C++20); the same
    // bits as the two's-complement values.
    h.add((u64(m.dx) << 32) ^ (u64(m.dy) << 16) ^ u64(m.direction));
    h.add((u64(m.end_heading) << 16) ^ u64(m.end_alpha));
    const schema::Primitive& p = lib.primitives[static_cast<std::size_t>(m.primitive)];
    h.add((u64(p.start_heading) << 16) ^ u64(p.start_alpha));
    // The record of the trajectory, not its samples (which a planner reading them on demand does not
    // hold): the stored footprints are taken when the records match. Sample edits that keep every
    // record are not noticed here; `lattice-factory verify` rebuilds the table from the samples.
    h.addInt(static_cast<int64_t>(schema::sampleCount(lib, static_cast<std::size_t>(m.primitive))));
    h.add(p.T);
    h.add(p.length_m);
    h.add(p.cost);
    h.add(p.verify_pos_err_m);
    h.add(p.verify_ang_err_rad);
  }
  return h.h;
}

}  // namespace g2t::runtime
