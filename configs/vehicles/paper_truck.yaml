# The full-size test rig of Ljungqvist et al. (Section V): truck with off-axle hitch, dolly, semitrailer.
# Lengths in metres, angles in radians. Body frames: x forward along the body, origin at the body's axle
# (trailer: rear axle; dolly: dolly axle; truck: rear axle).
name: paper_truck
geometry:
  L1: 4.66   # truck wheelbase
  L2: 3.75   # dolly axle to the truck's off-axle hitch
  L3: 7.59   # trailer rear axle to dolly axle
  M1: 0.8    # hitch behind the truck's rear axle
limits:                          # Section IV
  beta3_max: 1.5707963267948966  # pi/2
  beta2_max: 1.5707963267948966  # pi/2
  alpha_max: 0.7853981633974483  # pi/4, physical steering limit
  alpha_margin: 0.8              # primitives use 0.8 * alpha_max, leaving 20 % to a path-following controller
  omega_max: 1.5                 # rad/m (steering rate per metre of truck travel)
  u_max: 40.0                    # rad/m^2
footprint:
  trailer: {x_min: -1.5, x_max: 8.59, width: 2.6}  # 1.5 m behind the axle to 1.0 m beyond the dolly axle (L3 + 1.0)
  dolly:   {x_min: -1.0, x_max: 1.0, width: 2.0}   # 2 m square on the dolly axle
  truck:   {x_min: -1.0, x_max: 6.16, width: 2.6}  # 1.0 m behind the rear axle to 1.5 m ahead of the front axle (L1 + 1.5)
