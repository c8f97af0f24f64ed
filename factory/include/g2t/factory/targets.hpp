#pragma once
/// @file targets.hpp
/// Which two-point boundary value problems the factory poses (Section IV-A), and how the grid's
/// symmetries (model::gridSymmetries(), the dihedral group D4) reduce them to a few canonical ones.
///
/// A *start class* is a lattice state without position: (heading index, alpha_e index); primitives are
/// position invariant. A *transition* is a posed motion from a start class: heading change dk (steps,
/// unwrapped), final alpha index, final position (dx, dy) in grid cells, complexity level.
///
/// The posing rule (documented in factory/README.md): from every canonical start class, for each
/// configured heading change dk, each final alpha_e in Phi and each level:
///  - between two straight equilibria with dk == 0: end on the start heading's grid line,
///    n = max(1, round(straight_length_m / (|v| r))) steps of the heading vector v;
///  - otherwise: a reference trailer path whose curvature ramps linearly (over curvature_ramp_L3 * L3
///    metres) from the start equilibrium's curvature +-1/R3 to a peak of at most 1/turn_radius_m, is held,
///    and ramps to the final equilibrium's curvature, with the exact heading change (the difference of the
///    two grid-aligned angles). The end of that path, rounded to the nearest grid point, is the target.
///    (The trailer's path curvature is tan(beta3) / L3 and beta3 cannot jump, hence ramps, not arcs.)
/// Transitions that round to the same target keep the lowest level. Every other start class gets the
/// images of its canonical class's transitions under the symmetries that map one onto the other, so the
/// whole set is exactly symmetric.

#include <array>
#include <vector>

#include "g2t/factory/config.hpp"
#include "g2t/model/lattice.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::factory {

struct StartClass {
  int heading = 0;  ///< index into the heading set
  int alpha = 0;    ///< index into Phi
  bool operator==(const StartClass& o) const { return heading == o.heading && alpha == o.alpha; }
};

struct Transition {
  int start_heading = 0, start_alpha = 0;
  int dk = 0;         ///< end heading = start heading + dk (mod |Theta|)
  int end_alpha = 0;
  int dx = 0, dy = 0; ///< grid cells
  int level = 0;
  std::array<int, 7> key() const { return {start_heading, start_alpha, dk, end_alpha, dx, dy, level}; }
  bool operator<(const Transition& o) const { return key() < o.key(); }
  bool operator==(const Transition& o) const { return key() == o.key(); }
  int endHeading(int heading_count) const { return ((start_heading + dk) % heading_count + heading_count) % heading_count; }
};

/// The lattice of a config: grid-aligned headings, Phi and its equilibria.
schema::LatticeInfo makeLattice(const FactoryConfig& config);

/// Heading change from heading k to k + dk, rad, unwrapped with the sign of dk (the difference of the two
/// grid-aligned angles, not dk * 2 pi / |Theta|).
double headingChange(const schema::LatticeInfo& lattice, int k, int dk);

/// Signed trailer path curvature of the equilibrium of alpha_e, 1/m (0 for alpha_e = 0).
double trailerCurvature(const model::Geometry& g, double alpha_e);

/// A reference curvature profile: ramp kappa_i -> kappa_m, hold kappa_m, ramp kappa_m -> kappa_f.
struct CurvatureProfile {
  double kappa_i = 0, kappa_m = 0, kappa_f = 0;  ///< 1/m
  double ramp_m = 0, hold_m = 0;                ///< m of trailer path
};
/// The profile turning by exactly dtheta with |kappa_m| <= kappa_max when a hold is needed.
CurvatureProfile referenceProfile(double kappa_i, double kappa_f, double dtheta, double kappa_max, double ramp_m);
/// End (x, y, theta) of the profile's path from the origin at heading theta_i.
std::array<double, 3> integrateProfile(const CurvatureProfile& p, double theta_i);
/// The posing rule's target displacement (grid cells) for one transition and level.
model::GridVec referenceDisplacement(const FactoryConfig& c, const schema::LatticeInfo& lattice, StartClass sc, int dk,
                                     int end_alpha, const LevelConfig& level);

/// The image of a transition under grid symmetry s (positions, headings, alpha mirrored by reflections).
Transition transform(const Transition& t, const model::GridSymmetry& s, const schema::LatticeInfo& lattice);

/// The image of a start class under s.
StartClass transform(const StartClass& c, const model::GridSymmetry& s, const schema::LatticeInfo& lattice);

/// Orbit representatives of all start classes under D4 (the lexicographically smallest member of each
/// orbit), ascending. Paper lattice: 7 of 48.
std::vector<StartClass> canonicalStarts(const schema::LatticeInfo& lattice);

/// The transitions the rule poses from start class c (see the file comment), sorted, without duplicates.
std::vector<Transition> posedTransitions(const FactoryConfig& config, const schema::LatticeInfo& lattice, StartClass c);

/// The smallest image of t under D4 and the index of the symmetry that maps that image back onto t.
struct Canonical {
  Transition transition;
  int symmetry = 0;  ///< index into model::gridSymmetries(): symmetry(transition) == t
};
Canonical canonicalize(const Transition& t, const schema::LatticeInfo& lattice);

/// The whole forward plan: the unique canonical OCPs to solve, and every forward primitive of every start
/// class as an OCP index plus the symmetry that maps that OCP's solution onto it. Deterministic order.
struct ForwardPlan {
  std::vector<Transition> ocps;  ///< sorted
  struct Use {
    Transition transition;  ///< the forward primitive (its start class is any, not only canonical)
    int ocp = 0;
    int symmetry = 0;
  };
  std::vector<Use> primitives;  ///< sorted by transition
};
ForwardPlan planForward(const FactoryConfig& config, const schema::LatticeInfo& lattice);

}  // namespace g2t::factory
