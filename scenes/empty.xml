<!-- A flat floor and the robot: for tests and calibration runs. -->
<mujoco model="empty">
  <include file="../models/service_robot.xml"/>
  <visual>
    <map znear="0.01" zfar="50"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.55 0.55 0.55" rgb2="0.45 0.45 0.45"
             width="512" height="512"/>
    <material name="floor" texture="grid" texrepeat="20 20"/>
  </asset>
  <worldbody>
    <light name="sun" directional="true" pos="0 0 5" dir="0 0 -1" diffuse="0.8 0.8 0.8"/>
    <geom name="floor" type="plane" size="20 20 0.1" contype="3" conaffinity="3" material="floor"/>
  </worldbody>
  <custom>
    <!-- Robot start pose in the world: x (m), y (m), yaw (rad). -->
    <numeric name="robot_start" data="0 0 0"/>
  </custom>
</mujoco>
