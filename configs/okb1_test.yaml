# OKB-1 press head, test simulations of the reference study (sections 2.4 and 3.1): a static
# closing cover at the end of the gap and a sweep over the thread thickness angle. Each case runs
# to 8 s; the summary averages the cover pressure over the consolidated state, 4 to 8 s (Fig. 4),
# and results.h5 holds the cover pressure time series (Fig. 3).
# Run all cases with:  build/apps/pressdem sweep configs/okb1_test.yaml
# Units: SI (m, s, kg, N, Pa, rad/s); worm thickness angles in degrees.
name: okb1_test
material:
  density: 500              # kg/m^3 (Table 1)
  normal_stiffness: 2000    # N/m (Table 1)
  shear_stiffness: 2000     # N/m (Table 1)
  friction: 0.1             # (Table 1)
damping:
  model: local
  coefficient: 0.14         # (Table 1)
gravity: [0, -9.81, 0]      # m/s^2
walls:
  - {name: casing, type: casing, radius: 0.030, z_min: 0.0, z_max: 0.350}
  - {name: shaft,  type: shaft,  radius: 0.015, z_min: 0.0, z_max: 0.350, angular_velocity: pi}
  - name: worm
    type: worm
    z_start: 0.0
    tip_radius: 0.030
    root_radius: 0.015
    hand: left              # turning at +pi rad/s conveys toward +z
    angular_velocity: pi    # rad/s (Table 1)
    sections:
      - {length: 0.300, pitch: 0.050, thickness_angle: 90}   # swept below
  - {name: inlet_cover,  type: cover, z: 0.000, inner_radius: 0.015, outer_radius: 0.030, facing: +z}
  - {name: outlet_cover, type: cover, z: 0.350, inner_radius: 0.015, outer_radius: 0.030, facing: -z,
     angular_velocity: pi/2}   # static in z: the test runs' closing cover
particles:
  - structured_fill:
      radius: 0.0035
      inner_radius: 0.015
      outer_radius: 0.030
      z_range: [0.0, 0.350]
      helix_z_range: [0.0, 0.300]
      pitch: 0.050
time:
  dt_fraction: 0.7
  duration: 8.0             # s (Fig. 3 spans 8 s)
measurements:
  window_steps: 20000
  bin_width: 0.025
  casing: casing
  heat: true
  covers: [inlet_cover, outlet_cover]
  shaft: [worm, shaft]
  helicoid: {worm: worm, turns: 2}
  summary_from: 4.0         # s, the consolidated state (section 3.1)
  summary_to: 8.0
output:
  directory: results/okb1_test
  record_every: 200
  checkpoint_every: 50000
sweep:
  key: walls.worm.sections[0].thickness_angle
  values: [0, 22.5, 45, 67.5, 90, 112.5]   # degrees (section 3.1)
  threads: 1
