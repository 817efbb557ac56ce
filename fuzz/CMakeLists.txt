# libFuzzer targets for the project's parsers (fuzz/README.md). Built only with TESTBED_FUZZ=ON and
# clang (fuzz/instrument.cmake); every library is then instrumented too.
#
# testbed_add_fuzzer(name SOURCES... LIBS... MAX_LEN n MALLOC_LIMIT_MB n): the executable
# bin/<name>_fuzzer and a CTest test fuzz_<name> (label `fuzz`) that fuzzes for
# TESTBED_FUZZ_SECONDS seconds. The committed seeds in fuzz/corpus/<name>/ and the reproducers in
# fuzz/regressions/<name>/ are read, never written: new inputs go to a scratch corpus in the build
# folder (the first corpus directory, the only one libFuzzer writes to).
set(TESTBED_FUZZ_SECONDS 15 CACHE STRING "Seconds each `ctest -L fuzz` test fuzzes for")

function(testbed_add_fuzzer name)
  cmake_parse_arguments(F "" "MAX_LEN;MALLOC_LIMIT_MB" "SOURCES;LIBS" ${ARGN})
  add_executable(${name}_fuzzer ${F_SOURCES})
  target_link_libraries(${name}_fuzzer PRIVATE ${F_LIBS} testbed::flags)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)

  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch/${name})
  file(MAKE_DIRECTORY ${scratch})
  set(args -max_total_time=${TESTBED_FUZZ_SECONDS} -max_len=${F_MAX_LEN} -timeout=10
           -rss_limit_mb=1024 -malloc_limit_mb=${F_MALLOC_LIMIT_MB} -print_final_stats=1)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}.dict)
    list(APPEND args -dict=${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}.dict)
  endif()
  list(APPEND args ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND args ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()
  add_test(NAME fuzz_${name} COMMAND ${name}_fuzzer ${args})
  # A crash writes crash-<sha1> into the working directory: keep it out of the source tree.
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz WORKING_DIRECTORY ${scratch}/..
                       TIMEOUT 120)
  # Read by fuzz/run-all, which runs each target longer with the same limits.
  file(APPEND ${CMAKE_BINARY_DIR}/fuzz-targets.txt
       "${name} ${F_MAX_LEN} ${F_MALLOC_LIMIT_MB}\n")
endfunction()

file(WRITE ${CMAKE_BINARY_DIR}/fuzz-targets.txt "")

# Limits: MAX_LEN above the largest seed; MALLOC_LIMIT_MB (the largest single allocation allowed)
# well above what a valid input of MAX_LEN needs, so that memory out of proportion to the input is
# reported as a finding instead of passing unnoticed.
testbed_add_fuzzer(carmen SOURCES carmen_fuzzer.cpp LIBS testbed::hal
                   MAX_LEN 65536 MALLOC_LIMIT_MB 64)
testbed_add_fuzzer(recording SOURCES recording_fuzzer.cpp LIBS testbed::hal
                   MAX_LEN 65536 MALLOC_LIMIT_MB 128)
testbed_add_fuzzer(kobuki SOURCES kobuki_fuzzer.cpp LIBS testbed::kobuki
                   MAX_LEN 4096 MALLOC_LIMIT_MB 64)
testbed_add_fuzzer(robot_config SOURCES robot_config_fuzzer.cpp LIBS testbed::hal
                   MAX_LEN 16384 MALLOC_LIMIT_MB 64)

# The scenario reader lives in testbed::sim (MuJoCo, OSMesa, OpenCV). Without the simulation build
# its source, which needs only testbed::config (yaml-cpp) and hal, is compiled into the fuzzer.
if(TARGET testbed::sim)
  set(scenario_libs testbed::sim)
else()
  add_library(testbed_fuzz_scenario STATIC ${PROJECT_SOURCE_DIR}/sim/scenario.cpp)
  target_include_directories(testbed_fuzz_scenario PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(testbed_fuzz_scenario PUBLIC testbed::config testbed::hal
                        PRIVATE testbed::flags)
  set(scenario_libs testbed_fuzz_scenario)
endif()
testbed_add_fuzzer(scenario SOURCES scenario_fuzzer.cpp LIBS ${scenario_libs}
                   MAX_LEN 16384 MALLOC_LIMIT_MB 64)

# Memory in proportion to the input on a line far longer than -max_len (fuzz/long_line_test.cmake).
add_test(NAME fuzz_carmen_long_line
         COMMAND ${CMAKE_COMMAND} -DFUZZER=$<TARGET_FILE:carmen_fuzzer>
                 -DOUT=${CMAKE_CURRENT_BINARY_DIR}/scratch/long_line.log
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/long_line_test.cmake)
set_tests_properties(fuzz_carmen_long_line PROPERTIES LABELS fuzz TIMEOUT 120)
