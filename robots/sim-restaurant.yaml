# The simulated restaurant service robot (models/service_robot.xml, default profile) on its loop around
# the tables, headless: what `make run` maps. Geometry comes from the simulation's robot profile and
# camera (no `geometry` section), so the odometry believes the nominal values.
#   testbed map --robot robots/sim-restaurant.yaml --out out/default
name: sim-restaurant
camera: {backend: sim}
base: {backend: sim}
gyro: {backend: sim}
sim:
  # Paths are relative to this file's folder. The scenario names its scene (scenes/restaurant.xml),
  # the route, the people walking and the faults; see sim/sim_config.hpp for every key.
  scenario: ../scenarios/restaurant_loop.yaml
  # The simulation's seed derives from `testbed map --seed` / `testbed run --seed` (set sim.seed
  # to pin it). Sensor errors of a real base and Xtion (sim/error_presets.hpp: the figures and
  # where they come from); `--set sim.errors=harsh` or `ideal` to change them.
  errors: realistic
scan:
  mode: band          # every pixel between 5 cm and 1.2 m above the floor: table tops, chair seats
  beams: 160          # over the Xtion's 58 degrees: 0.37 degree a beam
  range_min: 0.45     # m
  range_max: 4.0      # m (the simulated Xtion returns up to 3.5 m; beyond is no return)
  band_min_z: 0.05    # m
  band_max_z: 1.2     # m
  surface_window: 0.010  # 1/m: a beam is the mean of its nearest surface's pixels (hal/depth_to_scan.hpp)
odometry:
  use_gyro: true      # delta_theta from the gyro (slip-free heading), eq. (3) replaced
  gyro_source: auto   # the simulated gyro integrates its angle, as a Kobuki's does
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
