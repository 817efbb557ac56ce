# Replay of a testbed recording of the Xtion + Kobuki robot (`testbed record`), with the robot's SLAM
# profile. replay.file is recognised by content (a recording starts with its magic, anything else is
# read as CARMEN), but a CARMEN lidar log wants the lidar defaults: robots/replay-lidar.yaml. The
# recording's geometry and intrinsics are used unless a geometry section is added here. Replays run
# as fast as they can.
#   testbed map --robot robots/replay.yaml --set replay.file=out/run.tbrec --out out/replay
name: replay
camera: {backend: replay}   # depth frames (recording) or laser scans (CARMEN)
base: {backend: replay}     # encoder samples (recording) or odometry (CARMEN)
gyro: {backend: replay}     # gyro samples (recording); a CARMEN log has none
replay:
  file: ../out/recording.tbrec   # relative to this file; --set replay.file=... is relative to the cwd
  format: auto
scan:
  mode: band
  beams: 160
  range_min: 0.45
  range_max: 4.0
odometry:
  use_gyro: true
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
