# The simulated robot with a Kobuki-like base, whose wheels and gyro reach the mapping code through the
# real Kobuki serial driver talking to the Kobuki emulator on a pseudo-terminal (hardware in the loop,
# in one process). The simulation runs paced to the wall clock, as a real base would.
#   testbed map --robot robots/sim-kobuki.yaml --out out/sim-kobuki --duration 60
name: sim-kobuki
camera: {backend: sim}
base:
  backend: kobuki
  port: emulator     # "emulator": start the Kobuki emulator on a pty, fed by this simulation
gyro:
  backend: kobuki
sim:
  scenario: ../scenarios/restaurant_loop.yaml
  profile: ../models/profiles/kobuki.yaml
  errors: realistic  # sim/error_presets.hpp; the seed derives from --seed
  realtime: true
scan:
  mode: band
  beams: 160
  range_min: 0.45
  range_max: 4.0
  surface_window: 0.010  # 1/m: a beam is the mean of its nearest surface's pixels (hal/depth_to_scan.hpp)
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
