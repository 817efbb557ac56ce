<!--
  The testbed's service robot: a restaurant delivery robot on a two-wheel differential base.
  Included by every scene at the top level: <include file="../models/service_robot.xml"/>.

  Frames: body "base" has its origin on the floor midway between the wheel contact points, x forward,
  y left, z up. The simulation resizes the wheels and the track from the robot profile
  (models/profiles/*.yaml) at load time; the numbers below are the default profile's.

  Names the simulation relies on (sim/simulation.cpp): body "base" (free joint "base_free"),
  bodies "wheel_left"/"wheel_right" with hinge joints "wheel_left_joint"/"wheel_right_joint",
  collision spheres "wheel_left_geom"/"wheel_right_geom" (geom group 3: not rendered), visual
  cylinders "wheel_left_visual"/"wheel_right_visual", velocity actuators "wheel_left_motor"/
  "wheel_right_motor", and the Xtion PRO LIVE camera "xtion".

  Size and mass: 0.45 m diameter, 1.0 m tall, about 43 kg (batteries low in the base).
-->
<mujoco model="service_robot">
  <!-- Physics for every scene (scenes include this file): 2 ms steps, implicit-in-velocity integration
       so the stiff velocity servos stay stable, elliptic friction cones for realistic wheel slip. -->
  <option timestep="0.002" integrator="implicit" cone="elliptic" impratio="2"/>

  <default>
    <!-- Collision layers (contype / conaffinity bits). Bit 1: everything (MuJoCo's default 1 / 1).
         Bit 2: the floor layer: wheels, casters and loose furniture (2 / 2) touch only the floor
         (scenes give it contype="3" conaffinity="3"), the robot's hull (1 / 3) and each other, not
         the static furniture; this keeps the collision pairs of a furnished scene few. -->
    <default class="robot">
      <geom contype="1" conaffinity="3" condim="3" friction="1.0 0.005 0.0001"/>
      <default class="robot_shell">
        <!-- Seen and weighed, not collided with (the hull below stands in for them). -->
        <geom contype="0" conaffinity="0" group="1"/>
      </default>
      <default class="robot_visual">
        <geom contype="0" conaffinity="0" group="1" mass="0"/>
      </default>
      <default class="robot_hull">
        <geom group="3" mass="0" rgba="0.5 0.5 0.5 0.3"/>
      </default>
      <default class="caster">
        <!-- Passive casters: frictionless point contacts (condim 1; priority makes the caster's condim
             win over the floor's, MuJoCo otherwise takes the larger), they only carry load. -->
        <geom type="sphere" size="0.025" contype="2" conaffinity="2" condim="1" priority="1"
              mass="0.2" rgba="0.15 0.15 0.15 1"/>
      </default>
      <default class="wheel">
        <!-- Collision: a sphere of the wheel's radius, touching the floor in one point under the axle
             (a cylinder touches along its width and scrubs when turning). Stiff contact (solref
             time constant 4 ms = 2 steps; priority makes it win over the floor's) so the tyre's
             soft-contact penetration, which shrinks the rolling radius, stays below 0.01 %. -->
        <geom type="sphere" size="0.0825" group="3" contype="2" conaffinity="2" mass="1.5"
              priority="1" solref="0.004 1"
              solimp="0.99 0.999 0.001" friction="1.2 0.005 0.0001" rgba="0.1 0.1 0.1 1"/>
        <!-- armature: the gearbox's reflected rotor inertia; damping: drivetrain losses. -->
        <joint type="hinge" axis="0 1 0" armature="0.05" damping="0.02"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="robot_shell" rgba="0.92 0.92 0.95 1" specular="0.4"/>
    <material name="robot_trim" rgba="0.95 0.55 0.1 1"/>
    <material name="robot_dark" rgba="0.12 0.12 0.14 1"/>
    <material name="robot_screen" rgba="0.1 0.3 0.6 1" emission="0.3"/>
  </asset>

  <worldbody>
    <body name="base" pos="0 0 0.002" childclass="robot">
      <freejoint name="base_free"/>
      <!-- Chassis with the batteries: most of the mass, low. -->
      <geom name="chassis" type="cylinder" size="0.225 0.16" pos="0 0 0.2" mass="28"
            material="robot_dark"/>
      <!-- Collision hull of everything above the chassis (column, trays, head): one cylinder. -->
      <geom name="hull" class="robot_hull" type="cylinder" size="0.225 0.32" pos="0 0 0.68"/>
      <!-- Column and serving trays. -->
      <geom name="column" class="robot_shell" type="cylinder" size="0.17 0.25" pos="-0.02 0 0.61"
            mass="8" material="robot_shell"/>
      <geom name="tray_low" class="robot_shell" type="cylinder" size="0.215 0.01" pos="0 0 0.62"
            mass="0.8" material="robot_trim"/>
      <geom name="tray_high" class="robot_shell" type="cylinder" size="0.215 0.01" pos="0 0 0.82"
            mass="0.8" material="robot_trim"/>
      <!-- Head with a display. -->
      <geom name="head" class="robot_shell" type="box" size="0.12 0.16 0.07" pos="-0.02 0 0.93"
            mass="2.5" material="robot_shell"/>
      <geom name="screen" class="robot_visual" type="box" size="0.005 0.13 0.05" pos="0.1 0 0.93"
            material="robot_screen"/>
      <!-- Xtion PRO LIVE housing (18 x 3.6 x 2.5 cm) on the chassis front; the camera sits just in
           front of it so it never sees its own robot. -->
      <geom name="xtion_housing" class="robot_shell" type="box" size="0.0125 0.09 0.018"
            pos="0.2125 0 0.45" mass="0.2" material="robot_dark"/>
      <geom name="xtion_bracket" class="robot_visual" type="box" size="0.03 0.03 0.01"
            pos="0.175 0 0.43" material="robot_dark"/>
      <!-- MJCF cameras look along their -z axis with +y up: xyaxes "0 -1 0 0 0 1" looks along the
           base's +x, level. fovy 45 deg: at 4:3 the horizontal field of view is 58 deg (Xtion). -->
      <camera name="xtion" pos="0.226 0 0.45" xyaxes="0 -1 0 0 0 1" fovy="45"/>

      <geom name="caster_front" class="caster" pos="0.165 0 0.025"/>
      <geom name="caster_rear" class="caster" pos="-0.165 0 0.025"/>

      <body name="wheel_left" pos="0 0.19 0.0825">
        <joint name="wheel_left_joint" class="wheel"/>
        <geom name="wheel_left_geom" class="wheel"/>
        <geom name="wheel_left_visual" class="robot_visual" type="cylinder" size="0.0825 0.02"
              zaxis="0 1 0" rgba="0.1 0.1 0.1 1"/>
      </body>
      <body name="wheel_right" pos="0 -0.19 0.0825">
        <joint name="wheel_right_joint" class="wheel"/>
        <geom name="wheel_right_geom" class="wheel"/>
        <geom name="wheel_right_visual" class="robot_visual" type="cylinder" size="0.0825 0.02"
              zaxis="0 1 0" rgba="0.1 0.1 0.1 1"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- Velocity servos on the wheels: torque = kv (omega_cmd - omega), limited to the motors'
         stall torque (Nm). The simulation writes omega_cmd (rad/s) from the base command. -->
    <velocity name="wheel_left_motor" joint="wheel_left_joint" kv="15" ctrllimited="true"
              ctrlrange="-30 30" forcelimited="true" forcerange="-12 12"/>
    <velocity name="wheel_right_motor" joint="wheel_right_joint" kv="15" ctrllimited="true"
              ctrlrange="-30 30" forcelimited="true" forcerange="-12 12"/>
  </actuator>
</mujoco>
