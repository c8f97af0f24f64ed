# The paper's whole setup (Ljungqvist et al., Sections III-V): the primitive library the planner uses for
# the three paper scenarios. Units: metres and radians. Every key is documented in factory/README.md.
name: paper
vehicle: vehicles/paper_truck.yaml   # relative to this file (or an inline mapping with the same keys)

lattice:
  resolution_m: 0.5                  # r
  headings: 16                       # |Theta|: (1,0), (2,1), (1,1), (1,2) and their rotations/reflections
  equilibria:
    trailer_radii_m: [20.0]          # Phi = {-a, 0, a}, a = 0.21150 rad from eq. (3) (paper: 0.2117)
    straight: true

primitives:
  heading_changes: [0, 1, -1, 2, -2, 4, -4]   # heading steps of 22.5 degrees
  levels:                            # three complexity levels (Fig. 3), roomiest first
    - {turn_radius_m: 24.0, curvature_ramp_L3: 2.0, straight_length_m: 8.0}
    - {turn_radius_m: 18.0, curvature_ramp_L3: 1.5, straight_length_m: 4.0}
    - {turn_radius_m: 14.0, curvature_ramp_L3: 1.2, straight_length_m: 2.0}

cost:
  backward_factor: 1.5               # backward metres cost 1.5 forward metres
  direction_switch_cost: 10.0        # m, added by the planner at every change of direction

solver:
  intervals: 40                      # Hermite-Simpson intervals
  time_weight: 0.0                   # the paper's objective: integral of 10 omega^2 + u^2 only
  max_iterations: 50                 # decides when hopeless problems stop (deterministic)
  stall_iterations: 10               # ... or earlier: still infeasible > 1e-3 and not halved in 10 iterations
  tolerance: 1.0e-8
  time_limit_s: 10.0                 # safety net only: CPU time depends on machine load

verification:
  position_tol_m: 1.0e-3
  angle_tol_rad: 1.0e-3
  step_m: 1.0e-3

reduction:
  m: 1.2
  # The table covers the paper scenarios' manoeuvres near the goal (the open-area U-turn reaches 29 m from
  # it): 30 m cut open-area expansions from 6314 (10 m) and 2651 (20 m) to 281. Cap 120 m: entries hold
  # min(true cost, 120 m) - 12 % of them are clipped (the costliest is 143.9 m), still admissible; the paper
  # scenarios' expansions (53 / 77 / 122) and plans are those of cap 200 m, and the table costs ~5 CPU s
  # instead of ~20-30 (the search area grows steeply with the cap). 19.7 MB in the library. Figures:
  # bench/README.md (Heuristic table); keys: factory/README.md.
  heuristic_radius_m: 30.0   # m
  heuristic_cost_cap_m: 120.0  # m; entries above it are clipped to it (0 = 2 sqrt(2) x radius)
