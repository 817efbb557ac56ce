# The user-facing CLI `build/bin/testbed` and its subcommands.
add_library(testbed_cli_args STATIC testbed/args.cpp)
target_include_directories(testbed_cli_args PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(testbed_cli_args PRIVATE testbed::flags)

add_executable(testbed
  testbed/main.cpp
  testbed/run_report.cpp
  testbed/update_reports.cpp
  testbed/stop_signals.cpp
  testbed/cmd_replay.cpp
  testbed/cmd_corrupt.cpp
  testbed/cmd_eval.cpp
  testbed/cmd_consistency.cpp
  testbed/cmd_map.cpp
  testbed/mapping_run.cpp
  testbed/peer_scan_log.cpp
  testbed/run_loops.cpp
  testbed/run_outputs.cpp
  testbed/cmd_record.cpp
  testbed/robot_factory.cpp
  testbed/backend_replay.cpp
  testbed/backend_sim.cpp
  testbed/backend_openni2.cpp
  testbed/cmd_kobuki_emulator.cpp
  testbed/corrupt_log.cpp
)
target_link_libraries(testbed PRIVATE testbed_cli_args testbed::slam testbed::hal testbed::flags)
# drivers: the Kobuki base and its emulator (`testbed kobuki-emulator`), the OpenNI2 camera.
target_link_libraries(testbed PRIVATE testbed::kobuki)
if(TESTBED_HAVE_OPENNI2)  # the Xtion through OpenNI2, for the robot factory
  target_link_libraries(testbed PRIVATE testbed::openni2)
  target_compile_definitions(testbed PRIVATE TESTBED_HAVE_OPENNI2)
endif()

if(TESTBED_BUILD_SIM)
  target_sources(testbed PRIVATE testbed/cmd_render.cpp testbed/cmd_simulate.cpp testbed/cmd_run.cpp)
  target_sources(testbed PRIVATE testbed/sim_kobuki_loop.cpp)  # robots/sim-kobuki.yaml
  target_compile_definitions(testbed PRIVATE TESTBED_HAVE_SIM)
  target_link_libraries(testbed PRIVATE testbed::sim)
  # report.png (drawn with OpenCV, which only the simulation requires; encoded by hal/png_image:
  # OpenCV's codecs library would load about 140 shared libraries at every start of the program).
  # Only the tests decode with OpenCV's codecs, a decoder independent of ours.
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
  target_sources(testbed PRIVATE testbed/report_image.cpp)
  target_link_libraries(testbed PRIVATE opencv_core opencv_imgproc)
  # Loop closure from color images (loop/, OpenCV).
  target_sources(testbed PRIVATE testbed/loop_closure.cpp)
  target_compile_definitions(testbed PRIVATE TESTBED_HAVE_LOOP)
  target_link_libraries(testbed PRIVATE testbed::loop)
  testbed_add_test(report_image_tests
                   SOURCES testbed/report_image_test.cpp testbed/report_image.cpp
                           testbed/png_image_opencv_test.cpp
                   LIBS testbed::slam testbed::hal opencv_core opencv_imgproc opencv_imgcodecs)
  target_include_directories(report_image_tests PRIVATE ${PROJECT_SOURCE_DIR})
endif()

# `testbed sweep`: a grid of `testbed run`s run here, or emitted for GNU parallel / Slurm, and
# summarised (its specs and grids read by testbed::config); built with the simulation it drives.
if(TESTBED_BUILD_SIM)
  add_library(testbed_sweep STATIC
    testbed/sweep_spec.cpp testbed/sweep_grid.cpp testbed/sweep_jobs.cpp testbed/sweep_local.cpp
    testbed/sweep_summary.cpp testbed/sweep_html.cpp testbed/sweep_compare.cpp)
  target_include_directories(testbed_sweep PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(testbed_sweep PUBLIC testbed::config testbed::hal PRIVATE testbed::flags)
  target_sources(testbed PRIVATE testbed/cmd_sweep.cpp)
  target_link_libraries(testbed PRIVATE testbed_sweep)
  testbed_add_test(sweep_tests
    SOURCES testbed/sweep_spec_test.cpp testbed/sweep_jobs_test.cpp testbed/sweep_summary_test.cpp
            testbed/sweep_compare_test.cpp
    LIBS testbed_sweep)
endif()

# the benchmark-case builder behind `testbed corrupt`.
testbed_add_test(corrupt_log_tests
  SOURCES testbed/corrupt_log_test.cpp testbed/corrupt_log.cpp
  LIBS testbed::slam)
target_include_directories(corrupt_log_tests PRIVATE ${PROJECT_SOURCE_DIR})

# The GMapping peer (tools/peers/): only when a GMapping built outside the tree by
# tools/peers/build-gmapping is named, -DTESTBED_GMAPPING_ROOT=DIR (DIR/include, DIR/libgmapping.a).
set(TESTBED_GMAPPING_ROOT "" CACHE PATH "GMapping built by tools/peers/build-gmapping (optional)")
if(TESTBED_GMAPPING_ROOT)
  if(NOT EXISTS "${TESTBED_GMAPPING_ROOT}/libgmapping.a")
    message(FATAL_ERROR "TESTBED_GMAPPING_ROOT=${TESTBED_GMAPPING_ROOT} has no libgmapping.a: "
                        "run tools/peers/build-gmapping first")
  endif()
  add_executable(gmapping-carmen peers/gmapping_carmen.cpp)
  # GMapping's headers are not ours: included as system headers so that their warnings stay theirs.
  target_include_directories(gmapping-carmen SYSTEM PRIVATE "${TESTBED_GMAPPING_ROOT}/include"
                                                            "${TESTBED_GMAPPING_ROOT}/export")
  target_link_libraries(gmapping-carmen PRIVATE "${TESTBED_GMAPPING_ROOT}/libgmapping.a"
                                                testbed::hal testbed::slam)
endif()

# The stop signals and the watchdog of the mapping commands.
testbed_add_test(peer_scan_log_tests
  SOURCES testbed/peer_scan_log_test.cpp testbed/peer_scan_log.cpp
  LIBS testbed::hal)
target_include_directories(peer_scan_log_tests PRIVATE ${PROJECT_SOURCE_DIR})

testbed_add_test(stop_signals_tests
  SOURCES testbed/stop_signals_test.cpp testbed/stop_signals.cpp)
target_include_directories(stop_signals_tests PRIVATE ${PROJECT_SOURCE_DIR})
