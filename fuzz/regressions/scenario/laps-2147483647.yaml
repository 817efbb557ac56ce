scene: x.xml
route:
  laps: 2147483647
  waypoints: [[0, 0], [1, 1]]
