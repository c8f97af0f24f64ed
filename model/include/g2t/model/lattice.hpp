#pragma once
/// @file lattice.hpp
/// The discrete state lattice of Section III: positions on a square grid of resolution r (m), trailer
/// headings theta3 from a grid-aligned set Theta, equilibrium steering angles alpha_e from Phi.
/// Also the symmetry group of the grid (rotations by 90 degrees and reflections, the dihedral group D4),
/// which maps the lattice onto itself exactly; a reflection maps alpha_e to -alpha_e.
///
/// Grid-aligned headings: heading k points along an integer vector (a, b), so that a straight motion
/// along it ends on a grid point after |(a, b)| * r metres.

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace g2t::model {

/// An integer grid vector (cells).
struct GridVec {
  int x = 0;
  int y = 0;
  bool operator==(const GridVec& o) const { return x == o.x && y == o.y; }
};

/// A set of grid-aligned headings, ordered counter-clockwise from +x (index 0 is angle 0).
struct HeadingSet {
  std::vector<GridVec> vectors;  ///< direction of heading k as the smallest integer vector
  std::vector<double> angles;    ///< atan2 of the vector, rad, in (-pi, pi]

  int size() const { return static_cast<int>(vectors.size()); }
  /// Index of the heading nearest to `theta` (rad, any real value).
  int nearest(double theta) const {
    int best = 0;
    double best_err = 1e9;
    for (int k = 0; k < size(); ++k) {
      const double e = std::abs(std::remainder(theta - angles[k], 2 * M_PI));
      if (e < best_err) {
        best_err = e;
        best = k;
      }
    }
    return best;
  }
};

/// Builds the grid-aligned set of `count` headings. `count` must be 4 or a multiple of 8 (up to 64).
/// In the first octant, heading angle 2 pi k / count is approximated by the integer vector (a, b),
/// 0 <= b <= a <= max(1, count / 8), of least angular error (ties: the smaller a). The octant is then
/// mirrored about y = x and rotated by multiples of 90 degrees. count = 16 gives the paper's set:
/// (1,0), (2,1), (1,1), (1,2) and their rotations.
inline HeadingSet gridAlignedHeadings(int count) {
  if (!(count == 4 || (count % 8 == 0 && count >= 8 && count <= 64))) {
    throw std::invalid_argument("heading count " + std::to_string(count) +
                                ": must be 4 or a multiple of 8 between 8 and 64");
  }
  std::vector<GridVec> octant;  // angles in [0, 45)
  const int per_octant = count / 8;
  const int amax = std::max(1, count / 8);
  for (int k = 0; k < per_octant; ++k) {
    const double target = 2 * M_PI * k / count;
    GridVec best{1, 0};
    double best_err = 1e9;
    for (int a = 1; a <= amax; ++a) {
      for (int b = 0; b < a; ++b) {
        const double e = std::abs(std::atan2(b, a) - target);
        if (e < best_err - 1e-12) {
          best_err = e;
          best = {a, b};
        }
      }
    }
    octant.push_back(best);
  }
  std::vector<GridVec> quadrant;  // angles in [0, 90)
  if (count == 4) {
    quadrant = {{1, 0}};
  } else {
    quadrant = octant;
    quadrant.push_back({1, 1});
    for (int k = per_octant - 1; k >= 1; --k) quadrant.push_back({octant[k].y, octant[k].x});
  }
  HeadingSet h;
  for (int q = 0; q < 4; ++q) {
    for (GridVec v : quadrant) {
      for (int i = 0; i < q; ++i) v = {-v.y, v.x};  // rotate by 90 degrees
      h.vectors.push_back(v);
      h.angles.push_back(std::atan2(static_cast<double>(v.y), static_cast<double>(v.x)));
    }
  }
  return h;
}

/// One element of D4 acting on grid vectors: (x, y) -> (m00 x + m01 y, m10 x + m11 y), a signed
/// permutation. `reflects` tells whether it reverses orientation (then alpha_e maps to -alpha_e).
struct GridSymmetry {
  int m00 = 1, m01 = 0, m10 = 0, m11 = 1;

  GridVec apply(GridVec v) const { return {m00 * v.x + m01 * v.y, m10 * v.x + m11 * v.y}; }
  bool reflects() const { return m00 * m11 - m01 * m10 < 0; }
  /// Maps an angle (rad): rotation adds, a reflection mirrors.
  double applyAngle(double theta) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return std::atan2(m10 * c + m11 * s, m00 * c + m01 * s);
  }
  GridSymmetry inverse() const { return {m00, m10, m01, m11}; }  // orthogonal: the transpose
  GridSymmetry compose(const GridSymmetry& inner) const {       // this after inner
    return {m00 * inner.m00 + m01 * inner.m10, m00 * inner.m01 + m01 * inner.m11,
            m10 * inner.m00 + m11 * inner.m10, m10 * inner.m01 + m11 * inner.m11};
  }
};

/// The 8 elements of D4, identity first, in a fixed order (rotations by 0, 90, 180, 270 degrees, then
/// the same followed by the reflection y -> -y).
inline std::array<GridSymmetry, 8> gridSymmetries() {
  std::array<GridSymmetry, 8> s;
  const GridSymmetry rot[4] = {{1, 0, 0, 1}, {0, -1, 1, 0}, {-1, 0, 0, -1}, {0, 1, -1, 0}};
  const GridSymmetry flip{1, 0, 0, -1};
  for (int i = 0; i < 4; ++i) {
    s[i] = rot[i];
    s[4 + i] = rot[i].compose(flip);
  }
  return s;
}

/// Index of the heading that symmetry `s` maps heading `k` to. Throws if the set is not closed under s
/// (never for gridAlignedHeadings()).
inline int mapHeading(const HeadingSet& h, const GridSymmetry& s, int k) {
  const GridVec v = s.apply(h.vectors.at(k));
  for (int j = 0; j < h.size(); ++j) {
    if (h.vectors[j] == v) return j;
  }
  throw std::logic_error("heading set is not closed under the grid symmetry");
}

/// mapHeading for every symmetry and heading: entry [s * |Theta| + k] is the image of heading k under
/// gridSymmetries()[s]. Throws like mapHeading.
inline std::vector<int> headingSymmetryTable(const HeadingSet& h) {
  const auto syms = gridSymmetries();
  std::vector<int> table(8 * static_cast<std::size_t>(h.size()));
  for (int s = 0; s < 8; ++s) {
    for (int k = 0; k < h.size(); ++k) table[static_cast<std::size_t>(s) * h.size() + k] = mapHeading(h, syms[s], k);
  }
  return table;
}

}  // namespace g2t::model
