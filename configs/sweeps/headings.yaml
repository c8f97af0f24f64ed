# Benchmark sweep over heading counts and equilibrium sets for the paper's vehicle.
name: headings
base: ../paper.yaml
headings: [8, 16, 32]
equilibria:
  - {alpha_e: [0.0]}
  - {trailer_radii_m: [20.0], straight: true}
  - {trailer_radii_m: [20.0, 40.0], straight: true}   # five angles
