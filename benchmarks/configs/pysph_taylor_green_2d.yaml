# sphfw's version of PySPH 1.0b2's Taylor-Green vortices with its WCSPH scheme
# (`pysph run taylor_green --scheme wcsph`), for benchmarks/pysph_comparison.py --case taylor_green.
#
# The same: the periodic unit box, U = 1 m/s, Re = 100 (nu = 0.01 m^2/s), 50 x 50 particles at
# PySPH's default; quintic spline with h = dx; continuity density; Tait, gamma = 7, c0 = 10 U,
# no background pressure; no artificial viscosity; Morris's laminar viscosity (PySPH's
# LaminarViscosity); XSPH with eps = 0.5; one evaluation of the rates per step (PySPH's
# PECIntegrator; sphfw's leapfrog).
# Differs: PySPH's rho0 is 1, sphfw's 1000 (the cost does not depend on it); PySPH takes a fixed
# dt = 0.25 h / (c0 + U), sphfw its cfl rule (steps are counted, not simulated time); sphfw runs its
# health checks every step.
scene:
  dimension: 2
  dx: 0.02
  rho0: 1000.0
  fluid:
    - box: {lower: [0.0, 0.0], upper: [1.0, 1.0]}
  domain: {lower: [0.0, 0.0], upper: [1.0, 1.0], periodic: [true, true]}
physics:
  kernel: {name: quintic_spline, h_factor: 1.0}
  density: continuity
  eos: {name: tait, gamma: 7.0, c0: 10.0}
  viscosity: {name: morris_laminar, nu: 0.01}
  position_correction: {name: xsph, epsilon: 0.5}
  initial_condition: {name: taylor_green, velocity: 1.0, length: 1.0}
  integrator: leapfrog
run:
  t_end: 10.0
output:
  every: 10.0
