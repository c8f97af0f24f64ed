# Fleet generation: 3 truck geometries x 2 heading counts x 2 equilibrium sets = 12 libraries, each from
# the paper's setup (configs/paper.yaml) with the point's vehicle, |Theta| and Phi.
name: fleet
base: ../paper.yaml
vehicles: [../vehicles/paper_truck.yaml, ../vehicles/city_rig.yaml, ../vehicles/long_haul.yaml]
headings:
  - {count: 8, heading_changes: [0, 1, -1, 2, -2]}   # steps of 45 degrees: up to 90
  - 16
equilibria:
  - {alpha_e: [0.0]}                             # straight only
  - {trailer_radii_m: [20.0], straight: true}    # {-a, 0, a}, the paper's Phi
