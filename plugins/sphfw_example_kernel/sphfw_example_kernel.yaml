# An example config for the kernel plugin sphfw_example_kernel:
# water 0.4 m deep in a small 2D tank (dx = 0.025 m).
#   sphfw run sphfw_example_kernel.yaml -o runs/sphfw_example_kernel
# At rest: the pressure stays close to rho g (H - y), the particles at rest (as the hydrostatic-tank
# validation of sphfw checks for its built-in kernels).
scene:
  dimension: 2
  dx: 0.025
  rho0: 1000.0
  gravity: [0.0, -9.81]
  fluid:
    - box: {lower: [0.0, 0.0], upper: [0.5, 0.4]}
  walls:
    - inner: {lower: [0.0, 0.0], upper: [0.5, 0.6]}
      layers: 3
      open: [top]
physics:
  kernel: {name: sphfw_example_kernel, h_factor: 1.15}
  density: continuity
  eos: {name: tait, gamma: 7.0}
  boundary: dynamic_particles
  viscosity: {name: monaghan_artificial, alpha: 0.1}
  integrator: symplectic
run:
  t_end: 1.0
output:
  every: 0.1
