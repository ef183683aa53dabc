# Water at rest in a tank: pressure must settle to rho g (H - z).
scene:
  dimension: 2
  dx: 0.025
  rho0: 1000.0
  gravity: [0.0, -9.81]
  fluid:
    - box: {lower: [0.0, 0.0], upper: [1.0, 1.0]}
  walls:
    - inner: {lower: [0.0, 0.0], upper: [1.0, 1.5]}
      layers: 3
      open: [top]
physics:
  # Wendland C2: the cubic spline lets particles pair up here after about 1.5 s (the minimum
  # pair distance fell to 0.34 dx by t = 4 s, measured); Wendland kernels do not pair
  # (Dehnen & Aly 2012): 0.89 dx at t = 4 s, kinetic energy decaying.
  kernel: {name: wendland_c2, h_factor: 1.5}
  density: continuity
  eos: {name: tait, gamma: 7.0}
  viscosity: {name: monaghan_artificial, alpha: 0.1}
  boundary: dynamic_particles
  integrator: symplectic
run:
  t_end: 2.0
output:
  every: 0.1
