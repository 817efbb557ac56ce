# Replay of a CARMEN laser log (a 180-degree lidar, e.g. ../shared/datasets/carmen/*.clf or a case
# from `testbed corrupt`) with the SLAM library's lidar defaults; robots/replay.yaml is the profile
# for recordings of the Xtion + Kobuki robot. `testbed replay --every-scan` runs this robot.
#   testbed map --robot robots/replay-lidar.yaml --set replay.file=tests/data/intel-300/log \
#       --set replay.ground_truth=tests/data/intel-300/groundtruth.txt --out out/intel-300
name: replay-lidar
camera: {backend: replay}   # the log's laser scans
base: {backend: replay}     # the log's odometry
gyro: {backend: none}       # a CARMEN log has no gyro
replay:
  file: ../out/log.clf      # relative to this file; --set replay.file=... is relative to the cwd
  format: carmen
slam:
  update_every_scan: true   # what the real-log benchmark (tools/bench-replay) measures
