# Tiny box for the run-level regression tests (tests/cli): plane walls, a lid pressing down,
# a lattice block, a random fill and one spinning ball, viscous damping, separate wall friction and
# no neighbour skin; the code paths the press scenes (tiny_press.yaml) do not take. Units: SI.
name: tiny_box
material:
  density: 1000
  normal_stiffness: 5000
  shear_stiffness: 4000
  friction: 0.3
  wall_friction: 0.2
damping:
  model: viscous
  coefficient: 0.3
gravity: [0, 0, -9.81]
walls:
  - {name: x_low,  type: plane, point: [-0.03, 0, 0], normal: [1, 0, 0]}
  - {name: x_high, type: plane, point: [0.03, 0, 0],  normal: [-1, 0, 0]}
  - {name: y_low,  type: plane, point: [0, -0.03, 0], normal: [0, 1, 0]}
  - {name: y_high, type: plane, point: [0, 0.03, 0],  normal: [0, -1, 0]}
  - {name: floor,  type: plane, point: [0, 0, 0],     normal: [0, 0, 1]}
  - {name: lid,    type: plane, point: [0, 0, 0.08],  normal: [0, 0, -1], velocity: [0, 0, -0.5]}
particles:
  - lattice:
      origin: [-0.0175, -0.0175, 0.0035]
      counts: [6, 6, 2]
      spacing: 0.007
      radius: 0.0034
      velocity: [0.3, 0.1, -0.2]   # m/s: slides along the floor into the x_high wall
  - random_fill:
      inner_radius: 0.0
      outer_radius: 0.025
      z_range: [0.02, 0.075]
      radius: 0.003
      count: 120
      seed: 7
      velocity: [-0.2, 0.3, -0.6]
  - ball: {position: [0, 0, 0.07], radius: 0.004, velocity: [0.05, 0, 0.4], omega: [0, 10, 0]}
neighbours:
  resort_every_steps: 500
time:
  dt_fraction: 0.9
  steps: 1400
measurements:
  window_steps: 300
  bin_width: 0.01
  z_range: [0.0, 0.1]
  heat: true
  shaft: []
output:
  directory: results/tiny_box
  record_every: 50
  snapshot_every: 400
  checkpoint_every: 700
  plots: false
