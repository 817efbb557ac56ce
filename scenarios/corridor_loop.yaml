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
