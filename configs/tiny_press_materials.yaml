# The tiny press of configs/tiny_press.yaml with two ball materials and a steel worm (docs/scenes.md
# "Materials"): seeds in the first turn, lighter, softer and rougher hull pieces in the second, and
# the worm and shaft of a stiffer material whose pairs with each ball material follow the pair rules.
# Run by tests/cli/test_materials.py. Units: SI; worm thickness angle in degrees.
name: tiny_press_materials
material:
  density: 500
  normal_stiffness: 2000
  shear_stiffness: 2000
  friction: 0.1
materials:
  hull: {density: 300, normal_stiffness: 1200, shear_stiffness: 1000, friction: 0.3}
  steel: {density: 7800, normal_stiffness: 20000, friction: 0.05}
damping:
  model: local
  coefficient: 0.14
gravity: [0, -9.81, 0]
walls:
  - {name: casing, type: casing, radius: 0.030, z_min: 0.0, z_max: 0.160}
  - {name: shaft,  type: shaft,  radius: 0.015, z_min: 0.0, z_max: 0.160, angular_velocity: 4*pi, material: steel}
  - name: worm
    type: worm
    z_start: 0.0
    tip_radius: 0.030
    root_radius: 0.015
    hand: left
    angular_velocity: 4*pi      # rad/s: faster than okb1 so that a short run shears the bed
    material: steel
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
      z_range: [0.0, 0.050]
      helix_z_range: [0.0, 0.050]
      pitch: 0.050
  - structured_fill:
      material: hull
      radius: 0.0035
      inner_radius: 0.015
      outer_radius: 0.030
      z_range: [0.050, 0.120]
      helix_z_range: [0.050, 0.100]
      pitch: 0.050
neighbours:
  skin: 0.0005                # m: lists kept over several steps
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
  directory: results/tiny_press_materials
  record_every: 50
  snapshot_every: 400
  checkpoint_every: 700
  plots: false
