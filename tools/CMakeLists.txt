# The user-facing CLI `build/bin/testbed` and its subcommands.
add_library(testbed_cli_args STATIC testbed/args.cpp)
target_include_directories(testbed_cli_args PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(testbed_cli_args PRIVATE testbed::flags)

add_executable(testbed
  testbed/main.cpp
  testbed/cmd_replay.cpp
  testbed/cmd_corrupt.cpp
  testbed/cmd_eval.cpp
  testbed/cmd_map.cpp
  testbed/cmd_record.cpp
  testbed/cmd_kobuki_emulator.cpp
)
target_link_libraries(testbed PRIVATE testbed_cli_args testbed::slam testbed::hal testbed::flags)

if(TESTBED_BUILD_SIM)
  target_sources(testbed PRIVATE testbed/cmd_render.cpp testbed/cmd_simulate.cpp)
  target_compile_definitions(testbed PRIVATE TESTBED_HAVE_SIM)
  # target_link_libraries(testbed PRIVATE testbed::sim)  -- enabled by the simulation issue
endif()
