# Kobuki-like profile (Yujin Kobuki / TurtleBot 2 base), values from the public kobuki_driver:
# wheel radius 0.035 m, wheel-to-wheel 0.230 m, tick_to_rad 0.002436916871363930 rad
# (2 pi / 0.0024369... = 2578.33 ticks per wheel revolution), maximum speed about 0.7 m/s.
# The simulation fits these wheels to the service robot's body (one robot model for every profile).
name: kobuki
wheel_radius_m: 0.035
track_width_m: 0.230
ticks_per_rev: 2578.33
max_wheel_speed: 20.0      # rad/s (0.7 m/s)
max_linear_accel: 1.0      # m/s^2
max_angular_accel: 4.0     # rad/s^2
