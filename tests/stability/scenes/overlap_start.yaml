# Stability test 5 through the command line: two reference balls overlapping by 0.6 R (centres
# 4.9 mm apart) and a third one apart, guards.max_overlap_fraction 0.5: `pressdem run` is stopped by
# the overlap guard at step 1 (exit 3), the message naming particles 1 and 2. Units: SI.
name: overlap_start
material: {density: 500, normal_stiffness: 2000, shear_stiffness: 2000, friction: 0.1}
damping: {model: local, coefficient: 0.14}
gravity: [0, -9.81, 0]
guards: {max_overlap_fraction: 0.5}
particles:
  - ball: {position: [0, -0.020, 0], radius: 0.0035}
  - ball: {position: [0, 0, 0], radius: 0.0035}
  - ball: {position: [0.0049, 0, 0], radius: 0.0035}
time: {steps: 1000}
output: {plots: false}
