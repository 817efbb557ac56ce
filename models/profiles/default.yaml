# Default profile: the testbed's restaurant service robot (models/service_robot.xml).
# Wheel radius and track as built in the MJCF; a 1024-line quadrature encoder on the wheel shaft
# (4096 ticks per wheel revolution).
name: default
wheel_radius_m: 0.0825     # m
track_width_m: 0.38        # m, wheel contact points' distance L
ticks_per_rev: 4096        # ticks per wheel revolution
max_wheel_speed: 12.0      # rad/s (about 1 m/s)
max_linear_accel: 0.8      # m/s^2, the base controller's command ramp
max_angular_accel: 3.0     # rad/s^2
