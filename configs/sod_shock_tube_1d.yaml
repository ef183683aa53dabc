# Sod's shock tube (Sod 1978; the review's gas expansion): an ideal gas (gamma = 1.4) at
# rho = 1, p = 1 on the left of x = 0.5 and rho = 0.125, p = 0.1 on the right, at rest; at
# t = 0.2 s the exact solution (Toro 1999, ch. 4) has a rarefaction, a contact at x = 0.685 and
# a shock at x = 0.850 (u* = 0.927, p* = 0.303).
#
# Equal-mass particles: 400 in [0, 0.5] (dx = 0.00125) and 50 in [0.5, 1] (dx = 0.01). The tube
# is extended to [-0.5, 1.5] so that the free ends, which expand into vacuum, stay outside
# 0.1 <= x <= 0.9 until t = 0.2 (their rarefaction travels 0.24 in that time).
scene:
  dimension: 1
  dx: 0.00125
  rho0: 1.0
  fluid:
    - box: {lower: [-0.5], upper: [0.5]}
      density: 1.0
      pressure: 1.0
    - box: {lower: [0.5], upper: [1.5]}
      dx: 0.01
      density: 0.125
      pressure: 0.1
physics:
  # Quintic spline at h = dx (support 3 dx). Measured L1 errors over 0.1 <= x <= 0.9 at t = 0.2
  # (density, velocity / u*, pressure): quintic h = dx 0.18 / 0.43 / 0.19 %; cubic spline
  # h = 1.3 dx 0.44 / 1.13 / 0.48 %, h = dx 0.13 / 0.38 / 0.13 %; Wendland C2 h = 1.5 dx
  # 0.49 / 0.90 / 0.55 % (docs/validation.md).
  kernel: {name: quintic_spline, h_factor: 1.0}
  density: summation
  # h = h_factor m / rho in 1D: a constant number of neighbours across the density jump.
  smoothing_length: benz_density
  eos: {name: ideal_gas, gamma: 1.4}
  energy: thermal
  # alpha = 1, beta = 2: Monaghan's (1992) values for shocks; the heating term returns what it
  # removes from the kinetic energy.
  viscosity: {name: monaghan_artificial, alpha: 1.0, beta: 2.0}
  integrator: predictor_corrector
run:
  t_end: 0.2
output:
  every: 0.05
