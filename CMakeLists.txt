cmake_minimum_required(VERSION 3.25)
project(testbed VERSION 0.1 LANGUAGES C CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are refused: use `cmake -S . -B build` (or `make`).")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TESTBED_BUILD_SIM "Build the MuJoCo simulation (needs MuJoCo, OSMesa, OpenCV)" ON)
option(TESTBED_WERROR "Treat warnings as errors (on in CI)" OFF)
set(TESTBED_WITH_OPENNI2 AUTO CACHE STRING "OpenNI2 depth-camera driver: AUTO (on when found), ON, OFF")
set(TESTBED_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")
option(TESTBED_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; instruments every target)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Project-wide warning and sanitizer flags live on an interface target every library links PRIVATE.
add_library(testbed_flags INTERFACE)
target_compile_options(testbed_flags INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${TESTBED_WERROR}>:-Werror>)
if(TESTBED_SANITIZE)
  target_compile_options(testbed_flags INTERFACE -fsanitize=${TESTBED_SANITIZE} -fno-omit-frame-pointer
                                                 -fno-sanitize-recover=all)
  target_link_options(testbed_flags INTERFACE -fsanitize=${TESTBED_SANITIZE})
endif()
add_library(testbed::flags ALIAS testbed_flags)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
find_package(yaml-cpp REQUIRED)

enable_testing()
include(GoogleTest)

# testbed_add_test(name SOURCES... LIBS ...): one GoogleTest binary registered with CTest.
function(testbed_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main testbed::flags)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "TESTBED_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

if(TESTBED_FUZZ)
  include(fuzz/instrument.cmake)  # before any library: all code is instrumented
endif()

add_subdirectory(slam)
add_subdirectory(hal)
add_subdirectory(config)

if(TESTBED_BUILD_SIM)
  add_subdirectory(sim)
  add_subdirectory(loop)  # OpenCV, which only the simulation requires
endif()

set(TESTBED_HAVE_OPENNI2 OFF)
if(NOT TESTBED_WITH_OPENNI2 STREQUAL "OFF")
  find_path(OPENNI2_INCLUDE_DIR OpenNI.h PATH_SUFFIXES openni2)
  find_library(OPENNI2_LIBRARY OpenNI2)
  if(OPENNI2_INCLUDE_DIR AND OPENNI2_LIBRARY)
    set(TESTBED_HAVE_OPENNI2 ON)
  elseif(TESTBED_WITH_OPENNI2 STREQUAL "ON")
    message(FATAL_ERROR "TESTBED_WITH_OPENNI2=ON but OpenNI2 was not found (apt-get install libopenni2-dev)")
  endif()
endif()
message(STATUS "testbed: simulation ${TESTBED_BUILD_SIM}, OpenNI2 driver ${TESTBED_HAVE_OPENNI2}")

add_subdirectory(drivers)
add_subdirectory(tools)
add_subdirectory(tests)
if(TESTBED_FUZZ)
  add_subdirectory(fuzz)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
