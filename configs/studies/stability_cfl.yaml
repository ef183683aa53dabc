# The stability map (docs/stability.md): the largest Courant number at which each integrator,
# with each viscosity, runs the hydrostatic tank (20 x 20 particles, dynamic boundary particles)
# for 1 s without a health-check stop. A tank at rest is the gentlest scene there is, so a
# scheme that is unstable here is unstable everywhere; what grows past the limit is the noise
# of the lattice and the wall. 8 x 4 x 19 = 608 points.
#
#   python docs/scripts/stability_map.py          # runs this study, redraws the map in the docs
#   sphfw study configs/studies/stability_cfl.yaml
#   sphfw study configs/studies/stability_cfl.yaml --map physics.timestep.cfl
base: ../hydrostatic_tank_2d.yaml
set: ["scene.dx=0.05", "run.t_end=1.0", "output.every=0.5"]
axes:
  physics.integrator: [euler, leapfrog, predictor_corrector, rk4, symplectic, tvd_rk3, velocity_verlet, verlet]
  physics.viscosity:
    - none
    - {name: monaghan_artificial, alpha: 0.01}
    - {name: monaghan_artificial, alpha: 0.1}
    - {name: morris_laminar, nu: 0.001}
  physics.timestep.cfl: [0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.2, 1.4, 1.6, 2.0, 2.5, 3.0, 4.0]
metrics:
  - energy_change
