# The end-to-end test's library (tests/e2e): small but real and paper-shaped. 16 headings, Phi = {-a, 0, a}
# (trailer radius 20 m, as the paper), heading changes 0, +-1, +-2, +-4 at one complexity level, all solved
# from eq. (4) by the factory, reduced (m = 1.2), with a 10 m heuristic table. ~17 s on 2 cores.
name: e2e
vehicle: ../../configs/vehicles/paper_truck.yaml
lattice:
  resolution_m: 0.5
  headings: 16
  equilibria: {trailer_radii_m: [20.0], straight: true}
primitives:
  heading_changes: [0, 1, -1, 2, -2, 4, -4]
  levels:
    - {turn_radius_m: 16.0, curvature_ramp_L3: 1.5, straight_length_m: 4.0}
cost:
  backward_factor: 1.5
  direction_switch_cost: 10.0
reduction:
  m: 1.2
  heuristic_radius_m: 10.0
