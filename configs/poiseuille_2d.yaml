# Plane Poiseuille flow started from rest (Morris, Fox & Zhu 1997, section 5.1): channel 1 mm
# wide, nu = 1e-6 m^2/s, body force 2e-4 m/s^2 along the periodic x axis, u_max = 2.5e-5 m/s.
# 40 particles across. Compared with the analytic profile in tests/test_poiseuille.py.
scene:
  dimension: 2
  dx: 2.5e-5
  rho0: 1000.0
  gravity: [2.0e-4, 0.0]
  hydrostatic_start: false
  fluid:
    - box: {lower: [0.0, 0.0], upper: [2.5e-4, 1.0e-3]}
  walls:
    - inner: {lower: [0.0, 0.0], upper: [2.5e-4, 1.0e-3]}
      layers: 4
      open: [left, right]
  domain: {lower: [0.0, -1.25e-4], upper: [2.5e-4, 1.125e-3], periodic: [true, false]}
physics:
  kernel: {name: quintic_spline, h_factor: 1.0}
  density: continuity
  viscosity: {name: morris_laminar, nu: 1.0e-6}
  # c0 = 50 u_max: Mach 0.02
  eos: {name: linear, c0: 1.25e-3}
run:
  t_end: 0.6
output:
  every: 0.01
