# Around the office's open-plan desk block (about 30 m), past the meeting room and the kitchenette,
# and on to close the loop; one person walking by the kitchenette.
scene: ../scenes/office.xml
robot: ../robots/sim-restaurant.yaml   # what `testbed run` maps it with (--robot to change)
start: {x: -7.7, y: -1.0, yaw_deg: 0}
route:
  speed: 0.45
  max_turn_rate: 0.8
  waypoints:
    - [2.0, -1.0]
    - [2.0, 4.3]
    - [-7.7, 4.3]
    - [-7.7, -1.0]
    - [-3.0, -1.0]
people:
  - body: person_1
    path: [[2.0, -4.5], [8.0, -4.5]]
    speed: 0.8
    pingpong: true

# What `testbed run` checks (tests/CMakeLists.txt runs it with seed 1, label groundtruth). Seeds 1-8
# with robots/sim-restaurant.yaml (realistic errors; the defaults of 2026-12-25 afternoon: the
# proposal's draw nearly at its mean, docs/ROBUSTNESS.md) gave ATE <=
# 0.046 m, final error <= 0.039 m, map precision >= 1.000 and recall >= 0.916 (within 2 cells); the
# limits leave 50 % on the errors and 0.1 on the map fractions. With the draw at half its spread
# before (the gyro's drift learnt), ATE <= 0.056 m, final error <= 0.074 m; earlier that day ATE <=
# 0.127 m, final error <= 0.397 m.
expect:
  ate_rmse_max_m: 0.07
  final_error_max_m: 0.06
  map_precision_min: 0.90
  map_recall_min: 0.81
  far_occupied_cells_max: 0   # no cell mapped over 0.5 m from every true wall (seeds 1-8: 0)
  false_loops_max: 0   # no false loop used (docs/LOOP_CLOSURE.md)
