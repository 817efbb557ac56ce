# Integration tests that cross layers (unit tests live beside the code they test).

# The layers of docs/ARCHITECTURE.md, include by include (slam <- hal_device <- sim, drivers; hal).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME check_layers
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/check-layers ${PROJECT_SOURCE_DIR})

# the RBPF on a committed CARMEN slice (tests/data), and the CLI's error paths.
testbed_add_test(replay_tests
  SOURCES replay_test.cpp
  LIBS testbed::hal testbed::slam)
target_compile_definitions(replay_tests PRIVATE TESTBED_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
testbed_add_test(cli_tests
  SOURCES cli_test.cpp)
add_dependencies(cli_tests testbed)
target_compile_definitions(cli_tests PRIVATE TESTBED_CLI="$<TARGET_FILE:testbed>"
                                             TESTBED_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")

# tools/bench-robustness end to end on tests/data (a variant paired against the defaults, --against).
add_test(NAME bench_robustness
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_robustness_test.sh $<TARGET_FILE:testbed>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_robustness PROPERTIES TIMEOUT 120)

# tools/calibration-evidence on a hand-made run (the scan's evidence against a ground truth).
add_test(NAME calibration_evidence
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibration_evidence_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(calibration_evidence PROPERTIES TIMEOUT 30)

# the HAL over the simulation (gyro fusion on a slipping run, record/replay of a simulated run).
if(TESTBED_BUILD_SIM)
  testbed_add_test(hal_sim_tests
    SOURCES hal_sim_test.cpp
    LIBS testbed::hal testbed::sim)
  target_compile_definitions(hal_sim_tests PRIVATE TESTBED_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
endif()
# `testbed map` / `testbed record` end to end (CARMEN replay, robot-file errors, record -> map).
testbed_add_test(map_cli_tests
  SOURCES map_cli_test.cpp)
add_dependencies(map_cli_tests testbed)
target_compile_definitions(map_cli_tests PRIVATE TESTBED_CLI="$<TARGET_FILE:testbed>"
                                                 TESTBED_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}"
                                                 $<$<BOOL:${TESTBED_BUILD_SIM}>:TESTBED_HAVE_SIM>)
# Both CLI tests share tests/run_testbed.hpp (included by its repository path).
target_include_directories(cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(map_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})

# `testbed sweep` end to end over real `testbed run`s (local, jobs.txt + --collect, errors); and
# for real under a single-node Slurm started by the script as root (label slurm, skipped (77)
# without root, slurm-wlm or munge).
if(TESTBED_BUILD_SIM)
  testbed_add_test(sweep_cli_tests
    SOURCES sweep_cli_test.cpp)
  add_dependencies(sweep_cli_tests testbed)
  target_compile_definitions(sweep_cli_tests PRIVATE TESTBED_CLI="$<TARGET_FILE:testbed>"
                                                     TESTBED_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
  target_include_directories(sweep_cli_tests PRIVATE ${PROJECT_SOURCE_DIR})
  add_test(NAME sweep_slurm
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm_test.sh $<TARGET_FILE:testbed>
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(sweep_slurm PROPERTIES LABELS slurm TIMEOUT 180 SKIP_RETURN_CODE 77)
  # A 2-run sweep's index.html loaded in headless Chromium: tables, rows, thumbnails decoded
  # (label html, skipped (77) without chromium).
  add_test(NAME sweep_html_chromium
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_html_chromium_test.sh
                   $<TARGET_FILE:testbed> ${PROJECT_SOURCE_DIR})
  set_tests_properties(sweep_html_chromium PROPERTIES LABELS html TIMEOUT 120 SKIP_RETURN_CODE 77)
endif()

# Ground-truth error tests (label `groundtruth`; alone: ctest -L groundtruth): every shipped
# scenario run end to end by `testbed run` (physics, depth at 30 Hz, virtual scan, 30-particle
# RBPF) must complete its route and meet the `expect:` limits in its file (set from seeds 1-8 with
# a margin; the file's comment has the figures). Exit 0 is the pass; 1 (stuck, time limit, error)
# and 3 (a limit failed) fail the test.
if(TESTBED_BUILD_SIM)
  foreach(scenario restaurant_loop restaurant_busy office_loop corridor_loop kobuki_square
                   restaurant_two_laps)
    add_test(NAME groundtruth.${scenario}
             COMMAND testbed run ${PROJECT_SOURCE_DIR}/scenarios/${scenario}.yaml --seed 1
                     --threads 1 --out ${CMAKE_BINARY_DIR}/groundtruth/${scenario})
    set_tests_properties(groundtruth.${scenario} PROPERTIES LABELS groundtruth TIMEOUT 600)
  endforeach()
endif()
