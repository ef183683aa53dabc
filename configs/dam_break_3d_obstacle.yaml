# SPHERIC benchmark Test 2 (Kleefsman, Fekken, Veldman, Iwanowski & Buchner 2005, J. Comput.
# Phys. 206, 363): a water column 1.228 x 1 x 0.55 m released in a tank 3.22 x 1 x 1 m against a
# box obstacle on the floor, 0.161 m long (x), 0.403 m wide (y, centred) and 0.161 m high, its face
# 1.1675 m from the column (the benchmark's frame mirrored in x, so the water runs towards +x:
# face at x = 3.22 - 0.6635 - 0.161 = 2.3955 m; PySPH's reading puts it at 2.42 m). Pressure
# probes P1 and P3 on that face's centre line at z = 0.021 and 0.101 m, as in PySPH's copy of the
# data (plugins/sphfw_std/data/kleefsman_*).
# docs/scripts/spheric_test2_report.py compares them with the experiment.
scene:
  dimension: 3
  dx: 0.025   # 104,326 particles (43,120 fluid, 22 over the column's depth)
  rho0: 1000.0
  gravity: [0.0, 0.0, -9.81]
  fluid:
    - box: {lower: [0.0, 0.0, 0.0], upper: [1.228, 1.0, 0.55]}
  walls:
    - inner: {lower: [0.0, 0.0, 0.0], upper: [3.22, 1.0, 1.0]}
      layers: 3
      open: [top]
    - obstacle: {lower: [2.3955, 0.2985, 0.0], upper: [2.5565, 0.7015, 0.161]}
      layers: 3
      open: [bottom]   # it stands on the tank's floor, whose walls lie below it
physics:
  kernel: {name: cubic_spline, h_factor: 1.3}
  density: continuity
  density_diffusion: {name: fourtakas, delta: 0.1}
  eos: {name: tait, gamma: 7.0}
  # water's own viscosity: at this resolution artificial viscosity (alpha = 0.1) acts as a
  # friction between the surge and the floor's wall particles, and delays its impact on the
  # obstacle (docs/validation.md); the density diffusion keeps the pressure smooth without it
  viscosity: {name: morris_laminar, nu: 1.0e-6}
  boundary: dynamic_particles
  integrator: symplectic
  timestep: {name: cfl, cfl: 0.25}
run:
  t_end: 1.2
output:
  every: 0.1
  probes:
    P1: {point: [2.3955, 0.5, 0.021], include_walls: false}
    P3: {point: [2.3955, 0.5, 0.101], include_walls: false}
  probe_every: 0.002
