# One loop around the middle row of tables of the restaurant, then on to the first lane's middle so
# the loop closes with overlap: about 32 m in about 100 s of simulated time. Static scene (no people,
# no faults): the default headless mapping run.
scene: ../scenes/restaurant.xml
robot: ../robots/sim-restaurant.yaml   # what `testbed run` maps it with (--robot to change)
profile: ../models/profiles/default.yaml
start: {x: -6.6, y: -1.65, yaw_deg: 0}
route:
  speed: 0.45          # m/s
  max_turn_rate: 0.8   # rad/s
  tolerance: 0.15      # m
  waypoints:
    - [5.9, -1.65]
    - [5.9, 1.65]
    - [-6.6, 1.65]
    - [-6.6, -1.65]
    - [0.0, -1.65]

# What `testbed run` checks (tests/CMakeLists.txt runs it with seed 1, label groundtruth). Seeds 1-8
# with robots/sim-restaurant.yaml (realistic errors; the defaults of 2026-12-25 afternoon: the
# proposal's draw nearly at its mean, docs/ROBUSTNESS.md) gave ATE <=
# 0.036 m, final error <= 0.041 m, map precision >= 0.961 and recall >= 0.904 (within 2 cells); the
# limits leave 50 % on the errors and 0.1 on the map fractions. With the draw at half its spread
# before (the gyro's drift learnt), ATE <= 0.045 m, final error <= 0.056 m; earlier that day ATE <=
# 0.051 m.
expect:
  ate_rmse_max_m: 0.06
  final_error_max_m: 0.07
  map_precision_min: 0.86
  map_recall_min: 0.80
  far_occupied_cells_max: 41  # cells mapped over 0.5 m from every true wall (seeds 1-8: 24-27)
  false_loops_max: 0   # no false loop used (docs/LOOP_CLOSURE.md)
