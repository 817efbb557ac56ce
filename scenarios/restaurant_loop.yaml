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

# What `testbed run` checks (tests/CMakeLists.txt runs it with seed 1, label groundtruth). Seeds
# 1-8 with robots/sim-restaurant.yaml (realistic errors, the gyro bias walk of 2026-12-24, returns
# in seen free space set aside, slam/free_space_returns.hpp, far returns scored across their wall,
# docs/ROBUSTNESS.md) gave ATE <= 0.066 m, final error <= 0.064 m, map precision >= 0.964 and
# recall >= 0.909 (within 2 cells); the limits leave 50 % on the errors and 0.1 on the map
# fractions.
expect:
  ate_rmse_max_m: 0.10
  final_error_max_m: 0.10
  map_precision_min: 0.86
  map_recall_min: 0.81
  far_occupied_cells_max: 45  # cells mapped over 0.5 m from every true wall (seeds 1-8: 22-30)
  false_loops_max: 0   # no false loop used (docs/LOOP_CLOSURE.md)
