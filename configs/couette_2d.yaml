# Couette flow started from rest (Morris, Fox & Zhu 1997, section 5.1): plates 1 mm apart, the
# upper one moving at U = 1.25e-5 m/s, nu = 1e-6 m^2/s, Re = U L / nu = 0.0125, periodic along x.
# 40 particles across the gap. Compared with the series solution in tests/test_couette.py.
scene:
  dimension: 2
  dx: 2.5e-5
  rho0: 1000.0
  hydrostatic_start: false
  fluid:
    - box: {lower: [0.0, 0.0], upper: [2.5e-4, 1.0e-3]}
  walls:
    # the lower plate, at rest
    - inner: {lower: [0.0, 0.0], upper: [2.5e-4, 1.0e-3]}
      layers: 4
      open: [left, right, top]
    # the upper plate: its particles carry U into the viscous terms and keep their positions
    - inner: {lower: [0.0, 0.0], upper: [2.5e-4, 1.0e-3]}
      layers: 4
      open: [left, right, bottom]
      velocity: [1.25e-5, 0.0]
  domain: {lower: [0.0, -1.25e-4], upper: [2.5e-4, 1.125e-3], periodic: [true, false]}
physics:
  # Quintic spline with h = dx, as Morris et al.
  kernel: {name: quintic_spline, h_factor: 1.0}
  density: continuity
  viscosity: {name: morris_laminar, nu: 1.0e-6}
  # c0 = 100 U: Mach 0.01
  eos: {name: linear, c0: 1.25e-3}
run:
  t_end: 0.6
output:
  every: 0.01
