<!-- Test scene for the renderer: a level camera 0.45 m above a floor, looking along +x at a wall
     whose face is at x = 3.0 m, a red box whose front face is at x = 2.0 m, and a yawed box that
     makes depth vary across columns. fovy 45 deg as an Xtion. -->
<mujoco model="box_room">
  <visual>
    <map znear="0.01" zfar="50"/>
  </visual>
  <statistic extent="5" center="2 0 0.5"/>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" diffuse="0.8 0.8 0.8"/>
    <geom name="floor" type="plane" size="10 10 0.1" rgba="0.6 0.6 0.6 1"/>
    <geom name="wall" type="box" pos="3.1 0 1" size="0.1 4 1" rgba="0.3 0.5 0.8 1"/>
    <geom name="red_box" type="box" pos="2.25 0.3 0.5" size="0.25 0.2 0.5" rgba="0.9 0.1 0.1 1"/>
    <geom name="yawed_box" type="box" pos="2.4 -0.6 0.4" size="0.2 0.3 0.4" euler="0 0 30"
          rgba="0.1 0.8 0.2 1"/>
    <!-- Only partly in view (left image edge), and out of view (behind, above): frustum culling must
         keep the first and may drop the others without changing the image. -->
    <geom name="edge_box" type="box" pos="2.0 1.0 0.5" size="0.1 0.1 0.5" rgba="0.8 0.8 0.2 1"/>
    <!-- Small balls whose centres are just outside the view but which poke into it: at the left image
         edge, at the image top, above the band of rows [300, 480) (its top 0.2946 m high 1.5 m ahead)
         and below the band [100, 130) (its bottom 0.678 m high 1.2 m ahead). -->
    <geom name="left_ball" type="sphere" pos="1.5 0.80 0.45" size="0.05" rgba="0.9 0.5 0.1 1"/>
    <geom name="top_ball" type="sphere" pos="2.3 -0.2 1.385" size="0.05" rgba="0.9 0.5 0.1 1"/>
    <geom name="band_ball" type="sphere" pos="1.6 -0.2 0.32" size="0.05" rgba="0.9 0.5 0.1 1"/>
    <geom name="low_ball" type="sphere" pos="1.3 -0.5 0.638" size="0.05" rgba="0.9 0.5 0.1 1"/>
    <geom name="behind_box" type="box" pos="-1.5 0 0.5" size="0.3 0.3 0.5" rgba="0.5 0.5 0.5 1"/>
    <geom name="high_ball" type="sphere" pos="1.0 0 2.5" size="0.3" rgba="0.5 0.5 0.5 1"/>
    <body name="robot" pos="0 0 0">
      <geom name="robot_body" type="cylinder" pos="0 0 0.2" size="0.2 0.2" rgba="0.2 0.2 0.2 1"/>
      <camera name="xtion" pos="0.1 0 0.45" xyaxes="0 -1 0 0 0 1" fovy="45"/>
    </body>
  </worldbody>
</mujoco>
