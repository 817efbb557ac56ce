# The restaurant loop with life in it: a waiter walking along the bar, a guest pacing by the east
# wall, the free chair pushed next to the robot's lane after 45 s, 1.5 s of dropped camera frames and
# 3 s of left-encoder slip (the encoder registers 70 % of the wheel's travel).
scene: ../scenes/restaurant.xml
robot: ../robots/sim-restaurant.yaml   # what `testbed run` maps it with (--robot to change)
profile: ../models/profiles/default.yaml
start: {x: -6.6, y: -1.65, yaw_deg: 0}
route:
  speed: 0.45
  max_turn_rate: 0.8
  tolerance: 0.15
  waypoints:
    - [5.9, -1.65]
    - [5.9, 1.65]
    - [-6.6, 1.65]
    - [-6.6, -1.65]
    - [0.0, -1.65]
people:
  - body: person_1
    path: [[-6.0, 2.55], [-1.0, 2.55]]
    speed: 0.9
    pingpong: true
  - body: person_2
    path: [[6.9, -2.5], [6.9, 0.4]]
    speed: 0.6
    start_s: 5
    pingpong: true
moves:
  - body: chair_free
    at_s: 45
    to: [2.6, -0.95, 30]   # x (m), y (m), yaw (deg)
faults:
  - type: camera_drop
    from_s: 20
    to_s: 21.5
  - type: encoder_slip
    wheel: left
    scale: 0.7
    from_s: 30
    to_s: 33

# What `testbed run` checks (tests/CMakeLists.txt runs it with seed 1, label groundtruth). Seeds 1-8
# with robots/sim-restaurant.yaml (realistic errors; the defaults of 2026-12-25 afternoon: the
# proposal's draw nearly at its mean, docs/ROBUSTNESS.md) gave ATE <=
# 0.122 m, final error <= 0.115 m, map precision >= 0.895 and recall >= 0.864 (within 2 cells); the
# limits leave 50 % on the errors and 0.1 on the map fractions. With the draw at half its spread
# before (the gyro's drift learnt), ATE <= 0.136 m, final error <= 0.111 m; earlier that day ATE <=
# 0.193 m.
# Before the people's returns were set aside, seed 1 was 0.332 m (the people in front of the
# 58-degree scan turned its heading).
expect:
  ate_rmse_max_m: 0.19
  final_error_max_m: 0.18
  map_precision_min: 0.79
  map_recall_min: 0.76
  far_occupied_cells_max: 30  # cells mapped over 0.5 m from every true wall (seeds 1-8: 10-20)
  false_loops_max: 0   # no false loop used (docs/LOOP_CLOSURE.md)
