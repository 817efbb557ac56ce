# testbed::hal — device interfaces, backend-independent processing (depth -> scan, odometry),
# robot configuration (YAML), recordings. Depends on testbed::slam and yaml-cpp.
add_library(testbed_hal
  hal_placeholder.cpp
)
add_library(testbed::hal ALIAS testbed_hal)
target_include_directories(testbed_hal PUBLIC ${PROJECT_SOURCE_DIR})
find_package(ZLIB REQUIRED)  # recordings' color frames (deflate)
target_link_libraries(testbed_hal PUBLIC testbed::slam yaml-cpp PRIVATE ZLIB::ZLIB testbed::flags)

# hal-core: scan conversion, odometry, robot files, recordings, replay, the mapping loop.
target_sources(testbed_hal PRIVATE
  depth_to_scan.cpp
  odometry.cpp
  mapping_loop.cpp
  run_mapping.cpp
  recording.cpp
  recording_writer.cpp
  recording_codec.cpp
  pose_interpolation.cpp
  replay_devices.cpp
  robot_config.cpp
  robot_config_rules.cpp
  config_entry.cpp
)
testbed_add_test(hal_core_tests
  SOURCES depth_to_scan_test.cpp odometry_test.cpp recording_test.cpp
           mapping_loop_test.cpp replay_devices_test.cpp robot_config_test.cpp
  LIBS testbed::hal)

# slam-tools: CARMEN logs, map/trajectory writers, option text, atomic output files.
target_sources(testbed_hal PRIVATE
  atomic_file.cpp
  output_set.cpp
  carmen_log.cpp
  carmen_stream.cpp
  grid_map_io.cpp
  options_text.cpp
  text_number.cpp
  trajectory_io.cpp
)
testbed_add_test(hal_io_tests
  SOURCES carmen_log_test.cpp carmen_stream_test.cpp grid_map_io_test.cpp options_text_test.cpp trajectory_io_test.cpp
          output_set_test.cpp file_paths_test.cpp
  LIBS testbed::hal)
