# A shorter distribution rig: short-wheelbase truck, short dolly, 6 m trailer. Metres and radians.
name: city_rig
geometry: {L1: 3.8, L2: 3.0, L3: 6.0, M1: 0.6}
limits: {beta3_max: 1.5707963267948966, beta2_max: 1.5707963267948966, alpha_max: 0.7853981633974483,
         alpha_margin: 0.8, omega_max: 1.5, u_max: 40.0}
footprint:
  trailer: {x_min: -1.2, x_max: 7.0, width: 2.55}   # L3 + 1.0
  dolly:   {x_min: -1.0, x_max: 1.0, width: 2.0}
  truck:   {x_min: -1.0, x_max: 5.2, width: 2.55}   # L1 + 1.4
