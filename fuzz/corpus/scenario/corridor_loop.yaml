# The paper's experiment: once around the 40 m x 20 m corridor loop (about 110 m) and on for 15 m past
# the start, closing the loop; about 4 minutes of simulated time at 0.6 m/s.
scene: ../scenes/corridor_loop.xml
robot: ../robots/sim-restaurant.yaml   # what `testbed run` maps it with (--robot to change)
start: {x: -15.0, y: -8.75, yaw_deg: 0}
route:
  speed: 0.6
  max_turn_rate: 0.8
  waypoints:
    - [18.75, -8.75]
    - [18.75, 8.75]
    - [-18.75, 8.75]
    - [-18.75, -8.75]
    - [0.0, -8.75]

# What `testbed run` checks (tests/CMakeLists.txt runs it with seed 1, label groundtruth). Seeds
# 1-3 with robots/sim-restaurant.yaml (realistic errors) gave ATE <= 1.325 m, final error <= 1.425 m,
# map precision >= 0.437 and recall >= 0.257 (within 2 cells); the limits leave 50 % on the errors
# and 0.1 on the map fractions. The paper's loop is not closed yet (issue 15): these limits
# guard against regressions, not the 0.25 m target.
expect:
  ate_rmse_max_m: 1.99
  final_error_max_m: 2.14
  map_precision_min: 0.34
  map_recall_min: 0.16
