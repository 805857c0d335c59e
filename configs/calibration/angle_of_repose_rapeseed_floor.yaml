# A calibration sweep: angle_of_repose_rapeseed.yaml with the seed-steel rolling friction of its walls
# swept from the library's 0.05 to 0.3 (the seeds' own values and the walls' sliding friction 0.36 as
# in the library), one case at a time on one thread: how much rolling resistance the steel floor needs
# to hold the heap's foot (docs/validation.md "Calibration"). Its companion
# angle_of_repose_rapeseed_rolling.yaml sweeps the seed-seed rolling friction on a floor that holds.
# Published: 25.4 to 28.5 deg (filling), Razavi et al. 2009 (in the material file).
# `pressdem sweep` writes results/angle_of_repose_rapeseed_floor/summary.csv (column angle_of_repose).
# Units: SI (m, s, kg, Pa).
name: angle_of_repose_rapeseed_floor
material: {from: ../materials/rapeseed.yaml, wall_rolling_friction: 0.05}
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
  key: material.wall_rolling_friction
  values: [0.05, 0.1, 0.2, 0.3]
  threads: 1
  parallel: 1
