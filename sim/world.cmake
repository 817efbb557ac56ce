# Simulation world: physics, robot, encoders, gyro, scenarios, HAL devices. (sim-core)
target_sources(testbed_sim PRIVATE sim_placeholder.cpp)
