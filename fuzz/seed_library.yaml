# The library fuzzers' seed (fuzz/run.sh): the smallest valid library the factory makes - 4 headings, one
# equilibrium, straight moves only, no heuristic window to speak of - ~100 KB against tiny_factory.yaml's
# ~290 KB, so each input costs ~1.9x less (fuzz_library_sealed side by side, 20 s each, twice: 152 / 142
# against 80 / 76 inputs/s, session 8) while every dataset and attribute of the format is present.
name: fuzz_seed
vehicle: ../configs/vehicles/paper_truck.yaml
lattice:
  resolution_m: 0.5
  headings: 4
  equilibria: {alpha_e: [0.0]}
primitives:
  heading_changes: [0]
  levels:
    - {turn_radius_m: 24.0, curvature_ramp_L3: 2.0, straight_length_m: 1.0}
solver:
  intervals: 12
reduction:
  heuristic_radius_m: 2
cost:
  backward_factor: 2.0
  direction_switch_cost: 5.0
