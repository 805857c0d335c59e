# A calibration sweep: angle_of_repose_rapeseed.yaml on a floor that holds the heap's foot, with the
# seed-seed rolling friction swept from 0 to 0.4 (pressdem's convention, docs/scenes.md "Rolling
# resistance"), one case at a time on one thread. On the library's steel floor (wall friction 0.36,
# wall rolling friction 0.05) the balls of the heap's foot roll away and the heap spreads whatever
# the seeds' own rolling friction (docs/validation.md "Calibration"); here the walls' sliding and
# rolling friction (0.6 and 0.3, above the seeds' own) keep the foot where it lands, as the seeds'
# shape does on a real plate, so that the angle shows what the ball-ball rolling friction gives.
# Published: 25.4 to 28.5 deg (filling), Razavi et al. 2009 (in the material file).
# `pressdem sweep` writes results/angle_of_repose_rapeseed_rolling/summary.csv (column angle_of_repose).
# Units: SI (m, s, kg, Pa).
name: angle_of_repose_rapeseed_rolling
material: {from: ../materials/rapeseed.yaml, rolling_friction: 0.10, wall_friction: 0.6, wall_rolling_friction: 0.3}
gravity: [0, 0, -9.81]
walls:
  - name: cylinder
    type: casing
    radius: 0.015
    z_min: 0.0
    z_max: 0.05
    velocity: [0, 0, 0.01]  # m/s: lifted
    start_time: 0.15        # s: once the poured bed has settled
  - {name: floor, type: plane, point: [0, 0, 0], normal: [0, 0, 1]}
particles:
  - random_fill:
      size: material
      inner_radius: 0.0
      outer_radius: 0.015
      z_range: [0.0, 0.045]
      count: 1500
      seed: 11
time:
  duration: 1.7             # s: settling, the lift (the cylinder clears the bed by 1.4 s) and the heap's settling
measurements:
  z_range: [0.0, 0.05]
  bin_width: 0.05
  window_steps: 10000
  angle_of_repose: {floor_z: 0.0, sectors: 8, fit_range: [0.2, 0.8]}
output:
  record_every: 2000
sweep:
  key: material.rolling_friction
  values: [0.0, 0.1, 0.2, 0.3, 0.4]
  threads: 1
  parallel: 1
