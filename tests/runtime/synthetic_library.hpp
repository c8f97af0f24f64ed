#pragma once
// A small, geometric primitive library built in memory for the runtime tests (no files, no solver).
//
// Honest about what it is: the trailer-axle paths are exact straight lines (alpha_e = 0, the exact
// equilibrium motion of eq. 1) and cubic Bezier turns between grid-aligned headings whose end points
// are rounded onto the grid; headings are the exact path tangents. Along a turn beta3, beta2 and
// alpha blend smoothly between the start and end equilibria (eq. 3) with a bump to the turning
// equilibrium in the middle. Turns are therefore NOT solutions of eq. (1) - they exercise the planner
// (geometry, costs, lattice bookkeeping), not the kinematics. Forward primitives are generated for the
// canonical headings 0, 1, 2 and mapped through all of D4, so the set is symmetric like a factory
// library; backward primitives are the forward ones reversed in time (Theorem 1).
#include "g2t/schema/library.hpp"

namespace g2t::runtime::synth {

struct SyntheticOptions {
  double resolution_m = 0.5;
  double turn_radius_m = 3.0;      // R3 of the nominal turn; sets alpha_e = +-steeringForTrailerRadius
  double backward_factor = 1.5;
  double direction_switch_cost = 2.0;
};

// A rig about half the paper's size (L3 = 3 m), so that tests run on small maps.
model::VehicleParams smallRig();

schema::Library makeSyntheticLibrary(const SyntheticOptions& options = {});

}  // namespace g2t::runtime::synth
