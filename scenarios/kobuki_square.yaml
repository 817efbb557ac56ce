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
