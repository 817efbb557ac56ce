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
odometry:
  use_gyro: true
slam:
  particles: 30
  linear_update: 0.25
  angular_update: 0.2
  max_range: 4.0
  max_usable_range: 3.5
  # Gyro-fused odometry is good to about 1 % (heading from the gyro, not the wheels), so the motion
  # noise is set to match it, and the narrow 58-degree scan is trusted less than for a lidar: matching
  # keeps the odometry prior (weight 3) and does not sweep headings. Measured on a recording of
  # scenarios/restaurant_loop.yaml, seeds 1-5: ATE 0.029-0.057 m (mean 0.041) against 0.060 m for
  # odometry alone; the filter's lidar defaults gave 0.22-0.26 m.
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
