# testbed::hal — device interfaces, backend-independent processing (depth -> scan, odometry),
# robot configuration (YAML), recordings. Depends on testbed::slam and yaml-cpp.
add_library(testbed_hal
  hal_placeholder.cpp
)
add_library(testbed::hal ALIAS testbed_hal)
target_include_directories(testbed_hal PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(testbed_hal PUBLIC testbed::slam yaml-cpp PRIVATE testbed::flags)
