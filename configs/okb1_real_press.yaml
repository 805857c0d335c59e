# The real-press regime (issue 29 item 7): the OKB-1 head of okb1_main.yaml filled with rapeseed
# balls of the seed library (Hertz-Mindlin, E = 150 MPa, constant-torque rolling resistance) against a
# servo cover far above the paper's 4 kPa: a sweep of two cases, 0.1 MPa (case 0) and 1 MPa (case 1),
# run one at a time: `pressdem run configs/okb1_real_press.yaml --case K`. At 1 MPa force chains at
# the worm's thread end pass the overlap guard near 0.49 s (docs/validation.md "The real-press regime").
# Units: SI (m, s, kg, N, Pa, rad/s); worm thickness angles in degrees.
name: okb1_real_press
material: {from: materials/rapeseed.yaml}
gravity: [0, -9.81, 0]      # m/s^2, the press axis (z) lies horizontal
walls:
  - {name: casing, type: casing, radius: 0.030, z_min: 0.0, z_max: 0.500}
  - {name: shaft,  type: shaft,  radius: 0.015, z_min: 0.0, z_max: 0.500, angular_velocity: pi}
  - name: worm
    type: worm
    z_start: 0.0
    tip_radius: 0.030       # thread tip at the casing radius
    root_radius: 0.015      # the shaft
    hand: left              # left-handed: turning at +pi rad/s conveys toward +z
    angular_velocity: pi    # rad/s (Table 1)
    sections:
      - {length: 0.300, pitch: 0.050, thickness_angle: 90}
  - {name: inlet_cover,  type: cover, z: 0.000, inner_radius: 0.015, outer_radius: 0.030, facing: +z}
  - name: outlet_cover
    type: cover
    z: 0.350                # starts at the end of the gap, then moves with the servo
    inner_radius: 0.015
    outer_radius: 0.030
    facing: -z
    angular_velocity: pi/2  # rad/s (Table 1)
    servo: {pressure: 1.0e6}
particles:
  - structured_fill:
      size: material
      inner_radius: 0.015
      outer_radius: 0.030
      z_range: [0.0, 0.350]
      helix_z_range: [0.0, 0.300]
      pitch: 0.050
time:
  duration: 0.8
  dt_fraction: 0.1          # of the Rayleigh step: at 0.3 the loaded pack's spins go unstable (docs/validation.md)
guards:
  max_overlap_fraction: 0.75  # force chains at the thread's end pass half a radius above 0.1 MPa
measurements:
  window_steps: 45000       # 0.05 s at the step of this material
  bin_width: 0.025          # m
  z_range: [0.0, 0.500]
  casing: casing
  heat: true
  covers: [inlet_cover, outlet_cover]
  shaft: [worm, shaft]
  helicoid: {worm: worm, turns: 2}
  summary_from: 0.6         # s: the cover at its pressure (0.1 MPa from about 0.45 s)
  summary_to: 0.8
output:
  directory: results/okb1_real_press
  record_every: 500
  snapshot_every: 180000
  checkpoint_every: 90000
sweep:
  key: walls.outlet_cover.servo.pressure
  values: [1.0e5, 1.0e6]   # Pa
