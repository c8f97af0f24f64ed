# A tiny lattice for end-to-end factory tests: 4 headings (90-degree steps), Phi = {0}, straight moves and
# 90-degree turns at one complexity level. 2 canonical OCPs.
name: tiny
vehicle: ../../configs/vehicles/paper_truck.yaml
lattice:
  resolution_m: 0.5
  headings: 4
  equilibria: {alpha_e: [0.0]}
primitives:
  heading_changes: [0, 1, -1]
  levels:
    - {turn_radius_m: 24.0, curvature_ramp_L3: 2.0, straight_length_m: 6.0}
cost:
  backward_factor: 2.0
  direction_switch_cost: 5.0
