# OKB-1 press head, reference scene (ARCHITECTURE.md §4): filled by the circle- and helix-driven
# method of the reference study (section 2.3) and settled under gravity with the worm still.
# Units: SI (m, s, kg, N, rad; angles of the worm in degrees where the key says so).
name: okb1_fill
material:
  density: 500              # kg/m^3 (Table 1)
  normal_stiffness: 2000    # N/m, ball-ball and wall-ball (Table 1)
  shear_stiffness: 2000     # N/m (Table 1)
  friction: 0.1             # global friction coefficient (Table 1)
damping:
  model: local              # Cundall/PFC local damping, gravity inside the damped force
  coefficient: 0.14         # Table 1
gravity: [0, -9.81, 0]      # m/s^2, the press axis (z) lies horizontal
walls:
  - {name: casing, type: casing, radius: 0.030, z_min: 0.0, z_max: 0.350}
  - {name: shaft,  type: shaft,  radius: 0.015, z_min: 0.0, z_max: 0.350}
  - name: worm
    type: worm
    z_start: 0.0
    tip_radius: 0.030       # thread tip at the casing radius
    root_radius: 0.015      # the shaft
    hand: left              # left-handed: turning at +omega conveys toward +z
    sections:
      - {length: 0.300, pitch: 0.050, thickness_angle: 90}   # six turns, quarter-pitch thick thread
  - {name: inlet_cover,  type: cover, z: 0.000, inner_radius: 0.015, outer_radius: 0.030, facing: +z}
  - {name: outlet_cover, type: cover, z: 0.350, inner_radius: 0.015, outer_radius: 0.030, facing: -z}
particles:
  - structured_fill:
      radius: 0.0035        # 7 mm balls: two fit radially in the 15 mm gap
      inner_radius: 0.015
      outer_radius: 0.030
      z_range: [0.0, 0.350]
      helix_z_range: [0.0, 0.300]   # helices between the threads, circles in the gap
      pitch: 0.050
time:
  dt_fraction: 0.7          # of dt_crit = 4.6e-5 s (the default)
  duration: 0.3             # s of settling
measurements:
  window_steps: 5000
  casing: casing
  covers: [inlet_cover, outlet_cover]
output:
  directory: results/okb1_fill
  record_every: 100
  snapshot_every: 5000
