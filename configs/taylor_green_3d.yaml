# Taylor–Green vortices in the periodic unit cube, U = 1 m/s, Re = U L / nu = 100: the 2D vortices
# of configs/taylor_green_2d.yaml (review section 4; Morris, Fox & Zhu 1997) in every x-y layer,
# w = 0. They stay an exact Navier–Stokes solution in 3D, so the kinetic energy decays as
# exp(-16 pi^2 t / Re) and the peak speed as exp(-8 pi^2 t / Re); what the cube adds over the
# square is the third axis of the neighbour search, the kernels' 3D normalisation and a periodic
# z along which the exact flow does nothing. The particles do not keep that symmetry: as the
# lattice disorders they move along z too (max |w| 0.017 m/s at t = 1 s, 4 % of the in-plane
# speed, at the shipped 20 x 20 x 20; docs/validation.md).
#
# The same delta+-SPH combination as the 2D scene (its comments say why each part is there).
scene:
  dimension: 3
  dx: 0.05
  rho0: 1000.0
  fluid:
    - box: {lower: [0.0, 0.0, 0.0], upper: [1.0, 1.0, 1.0]}
  domain: {lower: [0.0, 0.0, 0.0], upper: [1.0, 1.0, 1.0], periodic: [true, true, true]}
physics:
  kernel: {name: quintic_spline, h_factor: 1.0}
  density: continuity
  density_diffusion: antuono
  eos: {name: tait, c0: 10.0, background_pressure: 1000.0}
  viscosity: {name: morris_laminar, nu: 0.01}
  position_correction: {name: particle_shifting, coefficient: 4.0, reference_speed: 1.0}
  kernel_correction: {name: kernel_gradient_correction, form: symmetric}
  initial_condition: {name: taylor_green, velocity: 1.0, length: 1.0}
  integrator: symplectic
run:
  t_end: 1.0
output:
  every: 0.1
