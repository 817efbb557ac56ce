# hal/ is two libraries, one-way:
#
# testbed::hal_device — what a device backend (drivers/, sim/) needs and nothing more: the sensor
#   data and device interfaces, depth -> scan, wheel/gyro odometry, the robot's geometry, a device
#   section's keys (ConfigEntry, DeviceConfig) and their number grammar. Depends on testbed::slam's
#   data types only: no YAML, no file formats.
# testbed::hal — the application layer over it: robot files (YAML, read by testbed::config), the
#   mapping loop, recordings and their replay, CARMEN logs, the map and trajectory writers, SLAM
#   option text, atomic output files. Depends on testbed::hal_device, testbed::config and zlib.
# Its header-only files are listed too: tools/check-layers reads this list as the device level.
add_library(testbed_hal_device
  sensor_data.hpp
  devices.hpp
  robot_geometry.hpp
  file_paths.hpp
  config_entry.cpp
  device_config.cpp
  depth_to_scan.cpp
  odometry.cpp
  pose_interpolation.cpp
  text_number.cpp
)
add_library(testbed::hal_device ALIAS testbed_hal_device)
target_include_directories(testbed_hal_device PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(testbed_hal_device PUBLIC testbed::slam PRIVATE testbed::flags)
testbed_add_test(hal_device_tests
  SOURCES depth_to_scan_test.cpp odometry_test.cpp file_paths_test.cpp
  LIBS testbed::hal_device)

add_library(testbed_hal
  robot_config.cpp
  robot_config_rules.cpp
  mapping_loop.cpp
  run_mapping.cpp
  recording.cpp
  recording_writer.cpp
  recording_codec.cpp
  replay_devices.cpp
  carmen_log.cpp
  carmen_stream.cpp
  grid_map_io.cpp
  png_image.cpp
  trajectory_io.cpp
  options_text.cpp
  output_set.cpp
  atomic_file.cpp
)
add_library(testbed::hal ALIAS testbed_hal)
target_include_directories(testbed_hal PUBLIC ${PROJECT_SOURCE_DIR})
find_package(ZLIB REQUIRED)  # recordings' color frames (deflate), PNG images
target_link_libraries(testbed_hal PUBLIC testbed::hal_device
                      PRIVATE testbed::config yaml-cpp ZLIB::ZLIB testbed::flags)
# hal_core_tests: the mapping loop (also under ThreadSanitizer, slam/CMakeLists.txt), recordings,
# replay and robot files; hal_io_tests: logs, maps, trajectories, option text, output files.
testbed_add_test(hal_core_tests
  SOURCES recording_test.cpp mapping_loop_test.cpp device_scan_source_test.cpp
          replay_devices_test.cpp robot_config_test.cpp
  LIBS testbed::hal)
testbed_add_test(hal_io_tests
  SOURCES carmen_log_test.cpp carmen_stream_test.cpp grid_map_io_test.cpp options_text_test.cpp
          trajectory_io_test.cpp output_set_test.cpp png_image_test.cpp
  LIBS testbed::hal ZLIB::ZLIB)
