# sphfw's version of PySPH 1.0b2's WCSPH dam break (`pysph run dam_break_2d`, its default
# scheme), for benchmarks/pysph_comparison.py: the same work, step for step.
#
# The same: a 1 m x 2 m column in a 4 m x 4 m open tank, dx = 0.03 m, 4 wall layers; Wendland C2
# (PySPH's WendlandQuintic) with h = 1.3 dx; continuity density (walls by continuity too); Tait,
# gamma = 7, c0 = 10 sqrt(2 g H) = 62.6 m/s; Monaghan's artificial viscosity alpha = 0.1,
# beta = 0; XSPH with eps = 0.5; h from the density, h = 1.3 (m / rho)^(1/2) (PySPH's
# UpdateSmoothingLengthFerrari, sphfw's benz_density); one evaluation of the rates per step (PySPH's
# PECIntegrator predicts with the previous step's rates; sphfw's leapfrog is its one-evaluation
# equivalent).
# Differs: PySPH clamps the wall density at rho0 (Hughes & Graham); its walls sum the fluid
# only, sphfw's dynamic walls the walls too; PySPH's time step adapts with its own rule (both
# steps are counted, not the simulated time); sphfw runs its health checks every step.
scene:
  dimension: 2
  dx: 0.03
  rho0: 1000.0
  gravity: [0.0, -9.81]
  fluid:
    - box: {lower: [0.0, 0.0], upper: [1.02, 2.01]}
  walls:
    - inner: {lower: [0.0, 0.0], upper: [4.02, 4.02]}
      layers: 4
      open: [top]
physics:
  kernel: {name: wendland_c2, h_factor: 1.3}
  density: continuity
  smoothing_length: benz_density
  eos: {name: tait, gamma: 7.0, c0: 62.64}  # PySPH's 10 sqrt(2 g 2 m); sphfw's default takes H = 2.01 m
  viscosity: {name: monaghan_artificial, alpha: 0.1, beta: 0.0}
  position_correction: {name: xsph, epsilon: 0.5}
  boundary: dynamic_particles
  integrator: leapfrog
run:
  t_end: 10.0
output:
  every: 10.0
