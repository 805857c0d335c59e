# Dense bed benchmark scene: the 20 x 20 x 50 simple-cubic lattice of 7 mm balls at spacing 6.99 mm
# in a box of six plane walls, as in ../shared/peers/lammps_bed.in (LAMMPS's reading of the same bed).
# Units: SI throughout.
name: bed
material:
  density: 500            # kg/m^3
  normal_stiffness: 2000  # N/m
  shear_stiffness: 2000   # N/m
  friction: 0.1
damping:
  model: local
  coefficient: 0.14
gravity: [0, 0, -9.81]    # m/s^2
particles:
  - lattice:
      origin: [0.003495, 0.003495, 0.003495]   # first ball centre (m), half a spacing from the walls
      counts: [20, 20, 50]
      spacing: 0.00699                         # m
      radius: 0.0035                           # m
walls:
  - {name: x_low,  type: plane, point: [0, 0, 0],    normal: [1, 0, 0]}
  - {name: x_high, type: plane, point: [0.14, 0, 0], normal: [-1, 0, 0]}
  - {name: y_low,  type: plane, point: [0, 0, 0],    normal: [0, 1, 0]}
  - {name: y_high, type: plane, point: [0, 0.14, 0], normal: [0, -1, 0]}
  - {name: floor,  type: plane, point: [0, 0, 0],    normal: [0, 0, 1]}
  - {name: lid,    type: plane, point: [0, 0, 0.42], normal: [0, 0, -1]}
neighbours:
  skin: 0.001             # m, as LAMMPS's 'neighbor 0.001 bin'
time:
  dt: 1.0e-5              # s
  steps: 2200
