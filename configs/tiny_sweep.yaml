# Two-case sweep of the tiny press (configs/tiny_press.yaml) for tests/cli: the worm's speed,
# swept through the worm wall's name. `pressdem sweep configs/tiny_sweep.yaml` runs both cases into
# results/tiny_sweep/case_0 and case_1 and gathers results/tiny_sweep/summary.csv.
name: tiny_sweep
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
neighbours:
  skin: 0.0005
  resort_every_steps: 500
time:
  dt_fraction: 0.7
  steps: 1400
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
  directory: results/tiny_sweep
  record_every: 50
  snapshot_every: 400
  checkpoint_every: 700
  plots: false
sweep:
  key: walls.worm.angular_velocity     # the worm wall entered by its name
  values: [6.283185307179586, 12.566370614359172]   # rad/s: 1 and 2 turns per second
  threads: 1                           # OpenMP threads of each case
  parallel: 2                          # cases at once on this machine
