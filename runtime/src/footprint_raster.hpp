#pragma once
// Rasterisation of one swept footprint (a primitive's motion) or one standing rig into runs
// (internal). Implements the sampling bound of swept_footprint.hpp.

#include <array>
#include <vector>

#include "footprint_rows.hpp"
#include "g2t/model/body_poses.hpp"
#include "g2t/runtime/swept_footprint.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime::detail {

class FootprintRasterizer {
 public:
  /// Map cells of map_resolution_m with the lattice point at (phase_x, phase_y) cells inside its cell;
  /// delta = max_point_step_cells cells; motion rectangles grown by delta / 2 + extra_growth_m.
  FootprintRasterizer(const model::VehicleParams& vehicle, double map_resolution_m, double phase_x, double phase_y,
                      double max_point_step_cells, double extra_growth_m);

  /// Appends the runs of primitive p's swept footprint (offsets from the start lattice point's cell).
  /// `rows` is scratch space. Throws std::invalid_argument if the footprint spans more than 32000 cells.
  void motion(const schema::Primitive& p, RowSpans& rows, std::vector<FootprintRun>& out);
  /// Appends the runs of the rig standing at pose q: its exact rectangles, rasterised conservatively.
  void standing(const model::Pose<double>& q, RowSpans& rows, std::vector<FootprintRun>& out);

  /// Largest distance from each body's origin to a corner of its grown rectangle, m
  /// (trailer, dolly, truck).
  const std::array<double, 3>& cornerRadii() const { return rho_; }

 private:
  struct Polygon {
    double x[4], y[4];
  };
  void addPose(const model::VehicleParams& params, const model::Pose<double>& q);
  void rasterise(RowSpans& rows, std::vector<FootprintRun>& out);

  model::VehicleParams vehicle_, grown_;
  double inv_res_, phase_x_, phase_y_, delta_m_;
  std::array<double, 3> rho_{};
  std::vector<Polygon> polys_;  // scratch, cells
};

}  // namespace g2t::runtime::detail
