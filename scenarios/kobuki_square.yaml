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

# What `testbed run` checks (tests/CMakeLists.txt runs it with seed 1, label groundtruth). Seeds 1-8
# with robots/sim-restaurant.yaml (realistic errors, the defaults of 2026-12-25 afternoon) gave ATE
# <= 0.179 m, final error <= 0.347 m (the same as with the draw at half its spread before; odometry
# alone 0.073-0.084 m); the limits leave 50 % on the errors. The empty floor has no walls to match
# and no map limits.
expect:
  ate_rmse_max_m: 0.27
  final_error_max_m: 0.52
  false_loops_max: 0   # no false loop used (docs/LOOP_CLOSURE.md)
