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
# with robots/sim-restaurant.yaml (realistic errors; the defaults of 2026-12-25 evening: the
# calibration's evidence only where the likelihood is quadratic, docs/ROBUSTNESS.md) gave ATE <=
# 0.127 m, final error <= 0.397 m, map precision >= 0.927 and recall >= 0.830 (within 2 cells); the
# limits leave 50 % on the errors and 0.1 on the map fractions. The defaults of that morning (the
# odometry at the frame's time) gave ATE <= 0.126 m, final error <= 0.396 m, map precision >= 0.974
# and recall >= 0.834 on the same seeds.
expect:
  ate_rmse_max_m: 0.20
  final_error_max_m: 0.60
  map_precision_min: 0.82
  map_recall_min: 0.72
  far_occupied_cells_max: 0   # no cell mapped over 0.5 m from every true wall (seeds 1-8: 0)
  false_loops_max: 0   # no false loop used (docs/LOOP_CLOSURE.md)
