#include "footprint_symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "g2t/model/kinematics.hpp"

namespace g2t::runtime::detail {

namespace {

using Key = std::array<int, 7>;  // start heading, start alpha, end heading, end alpha, dx, dy, direction

/// Index of the alpha whose equilibrium is the mirror image of alpha a's, or -1.
std::vector<int> mirroredAlphas(const schema::LatticeInfo& lat) {
  std::vector<int> out(static_cast<std::size_t>(lat.alphaCount()), -1);
  for (int a = 0; a < lat.alphaCount(); ++a) {
    for (int b = 0; b < lat.alphaCount(); ++b) {
      if (std::abs(lat.alpha_e[b] + lat.alpha_e[a]) <= 1e-9 && std::abs(lat.beta3e[b] + lat.beta3e[a]) <= 1e-9 &&
          std::abs(lat.beta2e[b] + lat.beta2e[a]) <= 1e-9) {
        out[a] = b;
      }
    }
  }
  return out;
}

/// q's samples are s's image of p's, within tol.
bool samplesMatch(const schema::Primitive& p, const schema::Primitive& q, const model::GridSymmetry& s, double tol) {
  if (p.samples() != q.samples()) return false;
  const double sign = s.reflects() ? -1.0 : 1.0;
  const double turn = std::atan2(static_cast<double>(s.m10), static_cast<double>(s.m00));  // image of angle 0
  for (std::size_t i = 0; i < p.samples(); ++i) {
    const double x = p.state(i, model::kX3), y = p.state(i, model::kY3);
    if (std::abs(q.state(i, model::kX3) - (s.m00 * x + s.m01 * y)) > tol) return false;
    if (std::abs(q.state(i, model::kY3) - (s.m10 * x + s.m11 * y)) > tol) return false;
    const double th = turn + sign * p.state(i, model::kTheta3);
    if (std::abs(std::remainder(q.state(i, model::kTheta3) - th, 2 * M_PI)) > tol) return false;
    if (std::abs(q.state(i, model::kBeta3) - sign * p.state(i, model::kBeta3)) > tol) return false;
    if (std::abs(q.state(i, model::kBeta2) - sign * p.state(i, model::kBeta2)) > tol) return false;
  }
  return true;
}

/// Image index along one axis of the cell with index u on the source axis, coefficient c = +-1.
int mapIndex(int c, int u) { return c > 0 ? u : -u - 1; }

}  // namespace

std::vector<MotionSource> findSymmetricSources(const PrimitiveSet& set, double tol) {
  const auto& motions = set.motions();
  const schema::Library& lib = set.library();
  std::vector<MotionSource> out(motions.size());
  const int H = set.headingCount();
  std::vector<int> headings;
  try {
    headings = model::headingSymmetryTable(lib.lattice.headingSet());
  } catch (const std::logic_error&) {
    return out;  // not closed under D4: rasterise everything
  }
  const std::vector<int> mirror = mirroredAlphas(lib.lattice);
  std::map<Key, std::vector<uint32_t>> byKey;
  for (uint32_t m = 0; m < motions.size(); ++m) {
    const Motion& mo = motions[m];
    const schema::Primitive& p = lib.primitives[mo.primitive];
    byKey[{p.start_heading, p.start_alpha, mo.end_heading, mo.end_alpha, mo.dx, mo.dy, mo.direction}].push_back(m);
  }
  const auto syms = model::gridSymmetries();
  std::vector<char> done(motions.size(), 0);
  for (uint32_t m = 0; m < motions.size(); ++m) {
    if (done[m]) continue;
    done[m] = 1;  // rasterised
    const Motion& mo = motions[m];
    const schema::Primitive& p = schema::withSamples(lib, static_cast<std::size_t>(mo.primitive));
    for (int si = 1; si < 8; ++si) {
      const model::GridSymmetry& s = syms[si];
      const bool refl = s.reflects();
      const int sa = refl ? mirror[p.start_alpha] : p.start_alpha, ea = refl ? mirror[mo.end_alpha] : mo.end_alpha;
      if (sa < 0 || ea < 0) continue;
      const model::GridVec d = s.apply({mo.dx, mo.dy});
      const Key key{headings[si * H + p.start_heading], sa, headings[si * H + mo.end_heading], ea, d.x, d.y,
                    mo.direction};
      const auto it = byKey.find(key);
      if (it == byKey.end()) continue;
      for (uint32_t c : it->second) {
        if (done[c] || !samplesMatch(p, schema::withSamples(lib, static_cast<std::size_t>(motions[c].primitive)), s, tol)) continue;
        done[c] = 1;
        out[c] = {static_cast<int32_t>(m), static_cast<int8_t>(si)};
        break;
      }
    }
  }
  return out;
}

double symmetryMargin(const model::Geometry& g, const std::array<double, 3>& rho, double tol) {
  // |d p3| <= sqrt(2) tol, |d theta3| <= tol, |d theta2| <= 2 tol, |d theta1| <= 3 tol; then the bound
  // of swept_footprint.hpp per body. Interpolated poses mismatch by no more than the samples.
  const double p3 = std::sqrt(2.0) * tol;
  const double trailer = p3 + rho[0] * tol;
  const double dolly = p3 + g.L3 * tol + rho[1] * 2 * tol;
  const double truck = p3 + g.L3 * tol + g.L2 * 2 * tol + (g.M1 + rho[2]) * 3 * tol;
  return std::max({trailer, dolly, truck});
}

void mapRuns(const FootprintRun* begin, const FootprintRun* end, const model::GridSymmetry& s, RowSpans& rows,
             std::vector<FootprintRun>& out) {
  if (begin == end) return;
  const bool keeps_rows = s.m01 == 0;  // else x and y swap
  int row_lo = 1 << 30, row_hi = -(1 << 30);
  for (const FootprintRun* r = begin; r != end; ++r) {
    const int a = keeps_rows ? mapIndex(s.m11, r->dy) : mapIndex(s.m10, r->dx_begin);
    const int b = keeps_rows ? a : mapIndex(s.m10, r->dx_end - 1);
    row_lo = std::min({row_lo, a, b});
    row_hi = std::max({row_hi, a, b});
  }
  rows.reset(row_lo, row_hi + 1);
  for (const FootprintRun* r = begin; r != end; ++r) {
    if (keeps_rows) {
      const int a = mapIndex(s.m00, r->dx_begin), b = mapIndex(s.m00, r->dx_end - 1);
      rows.add(mapIndex(s.m11, r->dy), std::min(a, b), std::max(a, b));
    } else {
      const int x = mapIndex(s.m01, r->dy);
      for (int i = r->dx_begin; i < r->dx_end; ++i) rows.add(mapIndex(s.m10, i), x, x);
    }
  }
  rows.emit(out);
}

}  // namespace g2t::runtime::detail
