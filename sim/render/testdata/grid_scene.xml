<!-- Test scene for the ground-truth grid: shapes placed so that their cells on a 5 cm grid can be
     counted by hand (see ground_truth_grid_test.cpp). -->
<mujoco model="grid_scene">
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1"/>
    <geom name="wall" type="box" pos="1.1 0 0.5" size="0.1 1 0.5"/>
    <geom name="leg" type="cylinder" pos="-1 0.5 0.35" size="0.03 0.35"/>
    <geom name="table_top" type="box" pos="-1 0.5 0.74" size="0.3 0.3 0.02"/>
    <geom name="lamp" type="sphere" pos="0 1 1.3" size="0.2"/>
    <geom name="diamond" type="box" pos="0 -1 0.3" size="0.1 0.1 0.3" euler="0 0 45"/>
    <geom name="log" type="cylinder" pos="-1 -1 0.1" size="0.09 0.3" zaxis="1 0 0"/>
    <geom name="post" type="capsule" pos="1.5 -1.5 0.5" size="0.05 0.3"/>
    <geom name="hidden" type="box" pos="-1.5 1.5 0.5" size="0.2 0.2 0.2" group="3"/>
    <body name="robot" pos="1.5 1.5 0">
      <geom name="robot_body" type="box" pos="0 0 0.3" size="0.2 0.2 0.3"/>
    </body>
  </worldbody>
</mujoco>
