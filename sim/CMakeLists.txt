# testbed::sim — MuJoCo scene, off-screen OSMesa rendering, simulated sensors; implements the HAL.
