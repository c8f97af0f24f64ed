# Benchmark sweep over heading counts and equilibrium sets for the paper's vehicle.
name: headings
base: ../paper.yaml
headings:
  - {count: 8, heading_changes: [0, 1, -1, 2, -2]}
  - 16
  - {count: 32, heading_changes: [0, 1, -1, 2, -2, 4, -4, 8, -8]}
equilibria:
  - {alpha_e: [0.0]}
  - {trailer_radii_m: [20.0], straight: true}
  - {trailer_radii_m: [20.0, 40.0], straight: true}   # five angles
