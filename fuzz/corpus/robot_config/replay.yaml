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
  # The same profile as the simulated robot (robots/sim-restaurant.yaml: gyro-fused odometry noise,
  # matching that keeps the odometry prior and does not sweep headings on a narrow 58-degree scan);
  # the slam sections of the Xtion + Kobuki robot files are kept identical (robot_config_test checks
  # it). Its motion noise models a factory-calibrated base with a MEMS gyro (sim/error_presets.hpp,
  # `realistic`) with room to spare. Re-measure the motion noise on a recording of your own base.
  particles: 30
  linear_update: 0.25
  angular_update: 0.2
  max_range: 4.0
  max_usable_range: 3.5
  alpha_rot_from_rot: 0.03      # rad/rad
  alpha_rot_from_trans: 0.015   # rad/m
  alpha_trans_from_trans: 0.05  # m/m
  match_prior_weight: 1
  match_sweep_max: 0            # rad
