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

# What `testbed run` checks (tests/CMakeLists.txt runs it with seed 1, label groundtruth). Seeds 1-8
# with robots/sim-restaurant.yaml (realistic errors; the defaults of 2026-12-25 afternoon: the
# proposal's draw nearly at its mean, docs/ROBUSTNESS.md) gave ATE <=
# 0.052 m, final error <= 0.052 m, map precision >= 0.998 and recall >= 0.975 (within 2 cells); the
# limits leave 50 % on the errors and 0.1 on the map fractions. No cell was mapped occupied over 0.5
# m from every true wall on any of the 8. The loop is closed (one corridor, docs/LOOP_CLOSURE.md)
# and every loop used is true on all 8 (8-12 a run). With the draw at half its spread before, ATE
# <= 0.168 m and map precision >= 0.861 (the gyro's drift learnt); earlier that day ATE <= 0.158 m,
# precision >= 0.792.
expect:
  ate_rmse_max_m: 0.08
  final_error_max_m: 0.08
  map_precision_min: 0.89
  map_recall_min: 0.87
  far_occupied_cells_max: 0   # one corridor: no cell mapped over 0.5 m from every true wall
  false_loops_max: 0
  true_loops_min: 1
