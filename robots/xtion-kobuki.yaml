# The real robot: an ASUS Xtion PRO LIVE through OpenNI2 on a Kobuki base on /dev/ttyUSB0.
#   testbed map --robot robots/xtion-kobuki.yaml --out out/live      (Ctrl-C ends and writes the map)
# Measure and correct the geometry for your robot: the camera's optical centre above the floor
# (geometry.camera.z) and its pitch matter most for the obstacle band.
name: xtion-kobuki
geometry:
  wheel_radius: 0.035            # m, Kobuki
  track_width: 0.230             # m, Kobuki wheel-to-wheel
  ticks_per_revolution: 2578.33  # Kobuki: 2 pi / 0.002436916871363930 rad a tick
  camera: {x: 0.10, y: 0.0, z: 0.45, roll: 0.0, pitch: 0.0, yaw: 0.0}   # m, rad (pitch > 0 looks down)
camera:
  backend: openni2
  uri: ""            # "" any device; a serial number; a recording.oni; "Dummy" (OpenNI2's test device)
  mode: 640x480@30   # or 320x240@60
  color: true        # stream registered color too (recordings; loop-closure features)
base:
  backend: kobuki
  port: /dev/ttyUSB0
gyro:
  backend: kobuki    # the Kobuki's factory-calibrated gyro (same port)
scan:
  mode: band
  beams: 160
  range_min: 0.45
  range_max: 4.0
  band_min_z: 0.05
  band_max_z: 1.2
  surface_window: 0.010  # 1/m: a beam is the mean of its nearest surface's pixels (hal/depth_to_scan.hpp)
odometry:
  use_gyro: true
  gyro_source: auto  # the Kobuki reports its integrated angle
slam:
  # The depth-camera profile (slam/rbpf_profiles.cpp, with the reasons and where it was chosen):
  # the virtual 58-degree, 4 m scan, gyro-fused odometry noise, matching that keeps the odometry
  # prior and does not sweep headings, returns matched only where the last scan or the map
  # reaches (slam/reachable_returns.hpp), those at the end of the range scored across their wall
  # (slam/scan_normals.hpp), returns in seen free space (people walking by) set aside
  # (slam/free_space_returns.hpp), the odometry's scale and the gyro's drift learnt from the scan
  # (slam/odometry_calibration.hpp), loop closure from the color images (docs/LOOP_CLOSURE.md;
  # `--set slam.loop_closure=false` to compare), and each particle's pose drawn nearly at the
  # mean of its proposal (eq. (16)). One place for the four Xtion + Kobuki robot files; keys given
  # here go on top of it. On the simulated restaurant with the realistic sensor
  # errors it scores ATE 0.017-0.036 m against 0.17-0.20 m for odometry alone on restaurant_loop,
  # 0.048-0.071 m against 0.24-0.26 m with the people of restaurant_busy (`testbed run`, seeds 1-5,
  # 2026-12-25).
  # Re-measure the motion noise on a recording of your own base.
  profile: depth-camera
