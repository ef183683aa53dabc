# Lax's shock tube (Lax 1954), a common test of shock-capturing schemes: an ideal gas
# (gamma = 1.4) at rho = 0.445, u = 0.698, p = 3.528 on the left of x = 0.5 and rho = 0.5, u = 0,
# p = 0.571 on the right. At t = 0.14 s the exact solution (Toro 1999, ch. 4; sphfw/riemann.py)
# has a rarefaction from x = 0.131 to 0.271, a contact at x = 0.714 and a shock at x = 0.847
# (p* = 2.4661, u* = 1.5287; rho 0.3446 left and 1.3041 right of the contact).
#
# Equal-mass particles (m = 8.9e-4): dx = 0.002 in the left block, 0.89 dx = 0.00178 in the
# right one (rho_L dx_L = rho_R dx_R). The tube is extended so that the rarefactions from its
# free ends, which expand into vacuum, stay outside the compared window 0.1 <= x <= 0.9 until
# t = 0.14: the left block reaches x = -0.6 (its end's rarefaction runs into the gas at
# u + c = 4.03 and gets to -0.036), the right block's 393 particles reach 1.19954 (c = 1.26:
# to 1.02). The free ends' h reaches its bound h_max (4 h in 1D) within 20 steps; the run says
# so once.
scene:
  dimension: 1
  dx: 0.002
  # The blocks give their own densities; rho0 is the reference of a weakly compressible EOS
  # and is not used by the ideal gas (issue 35: h follows each particle's own m and rho).
  rho0: 0.5
  fluid:
    - box: {lower: [-0.6], upper: [0.5]}
      density: 0.445
      velocity: [0.698]
      pressure: 3.528
    - box: {lower: [0.5], upper: [1.19954]}
      dx: 0.00178
      density: 0.5
      pressure: 0.571
physics:
  # The Sod config's scheme: quintic spline at h = dx, summation density, h from each
  # particle's own mass and density (h = h_factor (m / rho)^(1/D)), thermal energy,
  # artificial viscosity alpha = 1, beta = 2 with its heating term, predictor-corrector.
  # Measured L1 errors over 0.1 <= x <= 0.9 at t = 0.14 (density / rho_L, velocity / u*,
  # pressure / p_L): 0.79 / 0.44 / 0.30 % (docs/validation.md).
  kernel: {name: quintic_spline, h_factor: 1.0}
  density: summation
  smoothing_length: benz_density
  eos: {name: ideal_gas, gamma: 1.4}
  energy: thermal
  viscosity: {name: monaghan_artificial, alpha: 1.0, beta: 2.0}
  integrator: predictor_corrector
run:
  t_end: 0.14
output:
  every: 0.035
