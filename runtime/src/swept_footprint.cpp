#include "g2t/runtime/swept_footprint.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "footprint_blocks.hpp"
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
  const auto& motions = set_->motions();
  // The safety margin: every body rectangle grown by margin_m on every side, standing and moving.
  model::VehicleParams vehicle = lib.vehicle;
  for (model::BodyRect* r : {&vehicle.footprint.trailer, &vehicle.footprint.dolly, &vehicle.footprint.truck}) {
    *r = {r->x_min - options.margin_m, r->x_max + options.margin_m, r->width + 2 * options.margin_m};
  }
  block_cells_ = options.block_cells;
  const int threads = std::min(model::resolveThreadCount(options.threads), 64);

  // Which motions are mapped from a symmetric one (only with the lattice point on a cell corner).
  std::vector<detail::MotionSource> source(motions.size());
  if (options.reuse_symmetries && phase_x_ == 0.0 && phase_y_ == 0.0) {
    source = detail::findSymmetricSources(*set_, kSymmetryTolerance);
  }
  reused_motions_ = static_cast<std::size_t>(
      std::count_if(source.begin(), source.end(), [](const detail::MotionSource& s) { return s.motion >= 0; }));
  double margin = 0.0;
  if (reused_motions_ > 0) {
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
      raster.motion(lib.primitives[motions[m].primitive], rows, shapes[m].runs);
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
    return [&](std::size_t m) { detail::buildBlocks(shapes[m], block_cells_); };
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
        detail::buildBlocks(s, block_cells_);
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
  runs_.reserve(run_total);
  blocks_.reserve(block_total);
  total_cells_ = 0;
  auto append = [&](detail::FootprintShape& s, std::vector<uint32_t>& run_index, std::vector<uint32_t>& block_index,
                    std::vector<CellBox>& boxes, std::size_t i) {
    const uint32_t base = static_cast<uint32_t>(runs_.size());
    run_index[i] = base;
    block_index[i] = static_cast<uint32_t>(blocks_.size());
    for (FootprintBlock b : s.blocks) {
      b.run_begin += base;
      blocks_.push_back(b);
    }
    runs_.insert(runs_.end(), s.runs.begin(), s.runs.end());
    boxes[i] = s.box;
    total_cells_ += s.cells;
    run_index[i + 1] = static_cast<uint32_t>(runs_.size());
    block_index[i + 1] = static_cast<uint32_t>(blocks_.size());
    std::vector<FootprintRun>().swap(s.runs);  // free as we go
    std::vector<FootprintBlock>().swap(s.blocks);
  };
  motion_runs_.assign(motions.size() + 1, 0);
  motion_blocks_.assign(motions.size() + 1, 0);
  motion_box_.resize(motions.size());
  for (std::size_t m = 0; m < motions.size(); ++m) append(shapes[m], motion_runs_, motion_blocks_, motion_box_, m);
  state_runs_.assign(static_cast<std::size_t>(starts) + 1, 0);
  state_blocks_.assign(static_cast<std::size_t>(starts) + 1, 0);
  state_box_.resize(static_cast<std::size_t>(starts));
  for (std::size_t s = 0; s < states.size(); ++s) append(states[s], state_runs_, state_blocks_, state_box_, s);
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

const FootprintRun* SweptFootprints::stateRunsBegin(int heading, int alpha) const {
  return runs_.data() + state_runs_.at(static_cast<std::size_t>(set_->startIndex(heading, alpha)));
}
const FootprintRun* SweptFootprints::stateRunsEnd(int heading, int alpha) const {
  return runs_.data() + state_runs_.at(static_cast<std::size_t>(set_->startIndex(heading, alpha)) + 1);
}
const FootprintBlock* SweptFootprints::stateBlocksBegin(int heading, int alpha) const {
  return blocks_.data() + state_blocks_.at(static_cast<std::size_t>(set_->startIndex(heading, alpha)));
}
const FootprintBlock* SweptFootprints::stateBlocksEnd(int heading, int alpha) const {
  return blocks_.data() + state_blocks_.at(static_cast<std::size_t>(set_->startIndex(heading, alpha)) + 1);
}
const CellBox& SweptFootprints::stateBox(int heading, int alpha) const {
  return state_box_.at(static_cast<std::size_t>(set_->startIndex(heading, alpha)));
}

std::size_t SweptFootprints::memoryBytes() const {
  return bytes(runs_) + bytes(blocks_) + bytes(motion_runs_) + bytes(state_runs_) + bytes(motion_blocks_) +
         bytes(state_blocks_) + bytes(motion_box_) + bytes(state_box_);
}

}  // namespace g2t::runtime
