# testbed::slam — the RBPF library. Links Eigen (and threads) only: no MuJoCo, OpenCV, OpenNI2, YAML.
add_library(testbed_slam
  pose2.cpp
)
add_library(testbed::slam ALIAS testbed_slam)
target_include_directories(testbed_slam PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(testbed_slam PUBLIC Eigen3::Eigen Threads::Threads PRIVATE testbed::flags)

testbed_add_test(slam_tests
  SOURCES pose2_test.cpp
  LIBS testbed::slam)
