# testbed::loop — place recognition from the camera's color and depth (ORB keyframes, retrieval,
# RANSAC verification). OpenCV and Eigen only: it depends on no testbed layer, and slam/ never
# depends on it (the filter gets relative poses with covariances, tools/ glue the two).
find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d)
add_library(testbed_loop
  keyframe.cpp
  place_recognizer.cpp
  rigid_transform_2d.cpp
)
add_library(testbed::loop ALIAS testbed_loop)
target_include_directories(testbed_loop PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(testbed_loop SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(testbed_loop PUBLIC Eigen3::Eigen ${OpenCV_LIBS} PRIVATE testbed::flags)

testbed_add_test(loop_tests
  SOURCES rigid_transform_2d_test.cpp place_recognizer_test.cpp
  LIBS testbed::loop)
