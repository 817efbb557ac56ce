# Replay: a testbed recording (`testbed record`) or a CARMEN log, chosen by replay.file (recognised by
# content: a recording starts with its magic, anything else is read as CARMEN). The recording's geometry
# and intrinsics are used unless a geometry section is added here. Replays run as fast as they can.
#   testbed map --robot robots/replay.yaml --set replay.file=out/run.tbrec --out out/replay
#   testbed map --robot robots/replay.yaml --set replay.file=tests/data/intel-slice.log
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
  particles: 30
  linear_update: 0.25
  angular_update: 0.2
  max_range: 4.0
  max_usable_range: 3.5
