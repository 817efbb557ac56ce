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
