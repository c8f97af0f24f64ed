# Sweep test: two vehicles on the tiny lattice, a duplicate of the first point, and an impossible point
# (alpha_e = 0.6 rad has no circular equilibrium for the paper rig: the limit is 0.5051 rad).
name: tiny
base: tiny_factory.yaml
vehicles: [../../configs/vehicles/paper_truck.yaml, ../../configs/vehicles/city_rig.yaml]
points:
  - {vehicle: ../../configs/vehicles/paper_truck.yaml}
  - {vehicle: ../../configs/vehicles/paper_truck.yaml, equilibria: {alpha_e: [-0.6, 0.0, 0.6]}}
