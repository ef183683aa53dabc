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
  kernel: {name: cubic_spline, h_factor: 1.3}
  density: continuity
  eos: {name: tait, gamma: 7.0}
  viscosity: {name: monaghan_artificial, alpha: 0.1}
  boundary: dynamic_particles
  integrator: symplectic
run:
  t_end: 2.0
output:
  every: 0.1
