# Stability test 1 through the command line: the settling bed (4 x 4 x 4 reference balls in an open
# plane box, gravity -z, local damping 0.14) with time.dt = 1.8e-4 s above dt_crit = 1.6018e-4 s and
# no force_dt: `pressdem check` and `pressdem run` refuse it (exit 2, the message names time.dt and
# dt_crit). Units: SI.
name: bed_dt_above_crit
material: {density: 500, normal_stiffness: 2000, shear_stiffness: 2000, friction: 0.1}
damping: {model: local, coefficient: 0.14}
gravity: [0, 0, -9.81]
walls:
  - {name: floor,  type: plane, point: [0, 0, 0],      normal: [0, 0, 1]}
  - {name: x_low,  type: plane, point: [-0.016, 0, 0], normal: [1, 0, 0]}
  - {name: x_high, type: plane, point: [0.016, 0, 0],  normal: [-1, 0, 0]}
  - {name: y_low,  type: plane, point: [0, -0.016, 0], normal: [0, 1, 0]}
  - {name: y_high, type: plane, point: [0, 0.016, 0],  normal: [0, -1, 0]}
particles:
  - lattice:
      origin: [-0.01155, -0.01155, 0.0045]
      counts: [4, 4, 4]
      spacing: 0.0077
      radius: 0.0035
      velocity: [0.03, 0.01, 0]
time: {dt: 1.8e-4, steps: 2000}
output: {plots: false}
