# Simulation world: physics, robot, encoders, gyro, scenarios, HAL devices.
target_sources(testbed_sim PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/robot_profile.cpp
  ${CMAKE_CURRENT_LIST_DIR}/simulation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/wheel_encoders.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gyro_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scenario.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scenario_runner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sim_devices.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sim_config.cpp
  ${CMAKE_CURRENT_LIST_DIR}/error_presets.cpp
  ${CMAKE_CURRENT_LIST_DIR}/wheel_odometry.cpp
)

testbed_add_test(sim_simulation_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/simulation_test.cpp
  LIBS testbed::sim)

testbed_add_test(sim_sensor_models_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/sensor_models_test.cpp
  LIBS testbed::sim)

testbed_add_test(sim_encoder_odometry_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/encoder_odometry_test.cpp
  LIBS testbed::sim)

testbed_add_test(sim_scenario_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/scenario_test.cpp
  LIBS testbed::sim)

testbed_add_test(sim_devices_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/sim_devices_test.cpp
  LIBS testbed::sim)

testbed_add_test(sim_config_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/sim_config_test.cpp
  LIBS testbed::sim)
