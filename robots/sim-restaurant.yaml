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
  # Gyro-fused odometry is good to about 1 % (heading from the gyro, not the wheels), so the motion
  # noise is set to match it, and the narrow 58-degree scan is trusted less than for a lidar: matching
  # keeps the odometry prior (weight 3) and does not sweep headings. Measured on a recording of
  # scenarios/restaurant_loop.yaml, seeds 1-5: ATE 0.029-0.057 m (mean 0.041) against 0.060 m for
  # odometry alone; the filter's lidar defaults gave 0.22-0.26 m. With the later library defaults
  # (occupied_log_odds -2.5, match_sigma 0.075; they were 0 and 0.05 then): `testbed map --robot
  # robots/sim-restaurant.yaml --seed S`, S = 1-5, ATE 0.022-0.047 m (mean 0.036); with 0 and 0.05,
  # 0.029-0.053 m (mean 0.040).
  alpha_rot_from_rot: 0.01      # rad/rad
  alpha_rot_from_trans: 0.005   # rad/m
  alpha_trans_from_trans: 0.02  # m/m
  match_prior_weight: 3
  match_sweep_max: 0            # rad
