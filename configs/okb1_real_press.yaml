# The real-press regime (issue 29 item 7): the OKB-1 head of okb1_main.yaml filled with rapeseed
# balls of the seed library (Hertz-Mindlin, E = 150 MPa, rolling resistance) and a servo cover
# holding 1 MPa instead of the paper's 4 kPa: see docs/validation.md "The real-press regime".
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
    servo: {pressure: 1.0e6, max_speed: 0.2}  # Pa, m/s: the cover reaches the bed sooner
particles:
  - structured_fill:
      size: material
      inner_radius: 0.015
      outer_radius: 0.030
      z_range: [0.0, 0.350]
      helix_z_range: [0.0, 0.300]
      pitch: 0.050
time:
  duration: 1.2
  dt_fraction: 0.1          # of the Rayleigh step: at 0.3 the loaded pack's spins go unstable (docs/validation.md)
measurements:
  window_steps: 45000       # 0.05 s at the step of this material
  bin_width: 0.025          # m
  z_range: [0.0, 0.500]
  casing: casing
  heat: true
  covers: [inlet_cover, outlet_cover]
  shaft: [worm, shaft]
  helicoid: {worm: worm, turns: 2}
  summary_from: 0.8         # s: the cover at 1 MPa (it reaches the bed near 0.4 s)
  summary_to: 1.2
output:
  directory: results/okb1_real_press
  record_every: 500
  snapshot_every: 180000
  checkpoint_every: 90000
