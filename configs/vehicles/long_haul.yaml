# A long-haul rig: long-wheelbase truck, long dolly drawbar, 9.5 m semitrailer axle distance. Metres, radians.
name: long_haul
geometry: {L1: 5.2, L2: 4.2, L3: 9.5, M1: 1.0}
limits: {beta3_max: 1.5707963267948966, beta2_max: 1.5707963267948966, alpha_max: 0.7853981633974483,
         alpha_margin: 0.8, omega_max: 1.5, u_max: 40.0}
footprint:
  trailer: {x_min: -1.8, x_max: 10.5, width: 2.6}   # L3 + 1.0
  dolly:   {x_min: -1.0, x_max: 1.0, width: 2.0}
  truck:   {x_min: -1.0, x_max: 6.7, width: 2.6}    # L1 + 1.5
