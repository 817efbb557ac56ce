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
odometry:
  use_gyro: true      # delta_theta from the gyro (slip-free heading), eq. (3) replaced
  gyro_source: auto   # the simulated gyro integrates its angle, as a Kobuki's does
slam:
  particles: 30
  linear_update: 0.25   # m: a 58 degree, 4 m scan overlaps little after GMapping's 1 m
  angular_update: 0.2   # rad
  max_range: 4.0        # m
  max_usable_range: 3.5 # m
  # The motion noise models the realistic preset's odometry (sim/error_presets.hpp) with room
  # to spare, about 3x its errors: the gyro's heading drifts about 3 deg/min (0.05 deg/s bias)
  # and the wheels read 1 % short, with slip on turns. The narrow 58-degree scan is trusted less
  # than a lidar's: matching keeps the odometry prior (weight 1) and does not sweep headings.
  # Chosen on scenarios/restaurant_loop.yaml seeds 1-3 (`testbed run`, issue 12's closing note
  # has the variants tried); seeds 4-6 and the other scenarios were not used to choose.
  alpha_rot_from_rot: 0.03      # rad/rad
  alpha_rot_from_trans: 0.015   # rad/m
  alpha_trans_from_trans: 0.05  # m/m
  match_prior_weight: 1
  match_sweep_max: 0            # rad
