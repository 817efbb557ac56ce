# Twice round the restaurant_loop route (about 70 m, 3 minutes at 0.45 m/s): the second lap passes
# every table set again, and the table sets are identical (scenes/restaurant.xml), so place
# recognition sees true loops and look-alike places all the way round. The loop-closure check of
# the restaurant (issue 15).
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
    - [5.9, -1.65]
    - [5.9, 1.65]
    - [-6.6, 1.65]
    - [-6.6, -1.65]
    - [0.0, -1.65]

# What `testbed run` checks (tests/CMakeLists.txt runs it with seed 1, label groundtruth); seeds 1-8
# with robots/sim-restaurant.yaml, the defaults of 2026-12-25 afternoon (the proposal's draw nearly
# at its mean): no false loop, 15-18 true; ATE 0.015-0.037 m (odometry alone 0.27-0.32 m).
expect:
  false_loops_max: 0   # the identical table sets must not close a false loop (docs/LOOP_CLOSURE.md)
  far_occupied_cells_max: 45  # cells mapped over 0.5 m from every true wall (seeds 1-8: 23-30)
