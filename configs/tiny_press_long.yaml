# The tiny press of configs/tiny_press.yaml run for 12000 steps (about 4 s on one core) with a
# checkpoint every 1600 steps: the scene of the kill and signal tests (tests/cli/test_kill.py,
# test_signals.py), which stop a run part-way and continue it from its last checkpoint.
name: tiny_press_long
material:
  density: 500
  normal_stiffness: 2000
  shear_stiffness: 2000
  friction: 0.1
damping:
  model: local
  coefficient: 0.14
gravity: [0, -9.81, 0]
walls:
  - {name: casing, type: casing, radius: 0.030, z_min: 0.0, z_max: 0.160}
  - {name: shaft,  type: shaft,  radius: 0.015, z_min: 0.0, z_max: 0.160, angular_velocity: 4*pi}
  - name: worm
    type: worm
    z_start: 0.0
    tip_radius: 0.030
    root_radius: 0.015
    hand: left
    angular_velocity: 4*pi      # rad/s: faster than okb1 so that a short run shears the bed
    sections:
      - {length: 0.100, pitch: 0.050, thickness_angle: 90}
  - {name: inlet_cover, type: cover, z: 0.000, inner_radius: 0.015, outer_radius: 0.030, facing: +z}
  - name: outlet_cover
    type: cover
    z: 0.120                    # 20 mm gap after the worm
    inner_radius: 0.015
    outer_radius: 0.030
    facing: -z
    angular_velocity: pi
    servo: {pressure: 4000}
particles:
  - structured_fill:
      radius: 0.0035
      inner_radius: 0.015
      outer_radius: 0.030
      z_range: [0.0, 0.120]
      helix_z_range: [0.0, 0.100]
      pitch: 0.050
# At 4 pi rad/s the thread end sweeps balls against the pile before the servo cover: pinched balls
# reach 0.3 to 0.5 of the radius late in the run (the paper's "stretched" balls). This scene tests
# stopping and restarting, not the contact limit, so the overlap guard sits above that.
guards:
  max_overlap_fraction: 0.8
neighbours:
  skin: 0.0005                # m: lists kept over several steps
  resort_every_steps: 500
time:
  dt_fraction: 0.7
  steps: 12000                # long enough to be killed or interrupted mid-run
measurements:
  window_steps: 300
  bin_width: 0.020
  z_range: [0.0, 0.160]
  casing: casing
  heat: true
  covers: [inlet_cover, outlet_cover]
  shaft: [worm, shaft]
  helicoid: {worm: worm, turns: 2}
output:
  directory: results/tiny_press_long
  record_every: 50
  snapshot_every: 2000
  checkpoint_every: 1600           # not a multiple of window_steps: checkpoints fall inside windows
  plots: false
