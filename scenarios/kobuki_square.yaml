# The Kobuki-like profile driving a 3 m square on the empty floor twice (odometry calibration run).
scene: ../scenes/empty.xml
robot: ../robots/sim-restaurant.yaml   # what `testbed run` maps it with (--robot to change)
profile: ../models/profiles/kobuki.yaml
start: {x: 0, y: 0, yaw_deg: 0}
route:
  speed: 0.3
  max_turn_rate: 1.0
  laps: 2
  waypoints:
    - [3, 0]
    - [3, 3]
    - [0, 3]
    - [0, 0]

# What `testbed run` checks (tests/CMakeLists.txt runs it with seed 1, label groundtruth). Seeds
# 1-3 with robots/sim-restaurant.yaml (realistic errors) gave ATE <= 0.116 m, final error <= 0.253 m; the limits leave 50 % on the errors
# and 0.1 on the map fractions. The empty floor has no walls: no map limits.
expect:
  ate_rmse_max_m: 0.17
  final_error_max_m: 0.38
  false_loops_max: 0   # no false loop used (docs/LOOP_CLOSURE.md)
