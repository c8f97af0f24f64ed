#pragma once
// Reuse of swept footprints across the grid symmetries (swept_footprint.hpp, "Symmetric reuse";
// internal): which motions are exact images of others, and mapping a footprint's cells.

#include <array>
#include <cstdint>
#include <vector>

#include "footprint_rows.hpp"
#include "g2t/model/lattice.hpp"
#include "g2t/model/vehicle.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/runtime/swept_footprint.hpp"

namespace g2t::runtime::detail {

/// Where a motion's cells come from: `motion` < 0 - rasterise it; else map motion `motion`'s cells by
/// model::gridSymmetries()[symmetry].
struct MotionSource {
  int32_t motion = -1;
  int8_t symmetry = 0;
};

/// For every motion of `set`: an earlier, rasterised motion whose stored poses (x3, y3, theta3, beta3,
/// beta2) the symmetry maps onto this motion's, sample by sample within `tol` (m for positions, rad for
/// angles; theta3 modulo 2 pi), or {-1, 0}. Candidates are found by their lattice bookkeeping (start and
/// end state, displacement, direction mapped by the symmetry) and then verified on the samples, so a
/// library whose images are not exact simply gets rasterised. All {-1, 0} if the heading set is not
/// closed under the symmetries.
std::vector<MotionSource> findSymmetricSources(const PrimitiveSet& set, double tol);

/// How far (m) any body point can move when every pose component of a sample moves by at most `tol`
/// (m, rad): the extra rectangle growth that keeps mapped footprints conservative. rho: the bodies'
/// corner radii, m (trailer, dolly, truck).
double symmetryMargin(const model::Geometry& g, const std::array<double, 3>& rho, double tol);

/// Appends the runs of the image under `s` of the footprint [begin, end) (sorted runs), for a lattice
/// point on the corner of its cell: cell (i, j) = [i, i + 1] x [j, j + 1] maps to the cell covering its
/// image square. `rows` is scratch space.
void mapRuns(const FootprintRun* begin, const FootprintRun* end, const model::GridSymmetry& s, RowSpans& rows,
             std::vector<FootprintRun>& out);

}  // namespace g2t::runtime::detail
