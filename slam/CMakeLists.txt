# testbed::slam — the RBPF library. Links Eigen (and threads) only: no MuJoCo, OpenCV, OpenNI2, YAML.
add_library(testbed_slam
  pose2.cpp
  correlative_search.cpp
  grid_render.cpp
  map_update.cpp
  motion_model.cpp
  odometry_calibration.cpp
  prepared_scan.cpp
  scan_normals.cpp
  proposal.cpp
  loop_correction.cpp
  loop_pose_graph.cpp
  loop_observation.cpp
  rbpf.cpp
  rbpf_loop.cpp
  rbpf_update.cpp
  rbpf_options.cpp
  rbpf_profiles.cpp
  reachable_returns.cpp
  map_history.cpp
  free_space_returns.cpp
  resampling.cpp
  scan_consistency.cpp
  scan_matcher.cpp
  thread_pool.cpp
  tiled_grid.cpp
)
add_library(testbed::slam ALIAS testbed_slam)
target_include_directories(testbed_slam PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(testbed_slam PUBLIC Eigen3::Eigen Threads::Threads PRIVATE testbed::flags)

# Synthetic room and runs for the tests and benchmarks: not part of the library.
add_library(testbed_slam_synthetic STATIC synthetic_room.cpp)
target_link_libraries(testbed_slam_synthetic PUBLIC testbed::slam PRIVATE testbed::flags)

testbed_add_test(slam_tests
  SOURCES pose2_test.cpp
          rbpf_profiles_test.cpp
          update_gate_test.cpp
          correlative_search_test.cpp
          map_update_test.cpp
          reachable_returns_test.cpp
          map_history_test.cpp
          free_space_returns_test.cpp
          motion_model_test.cpp
          odometry_calibration_test.cpp
          proposal_test.cpp
          rbpf_test.cpp
          rbpf_widen_test.cpp
          rbpf_lost_step_test.cpp
          rbpf_free_space_test.cpp
          rbpf_reach_test.cpp
          rbpf_calibration_test.cpp
          rbpf_loop_test.cpp
          loop_correction_test.cpp
          loop_pose_graph_test.cpp
          resampling_test.cpp
          scan_consistency_test.cpp
          scan_matcher_test.cpp
          window_nearest_test.cpp
          scan_normals_test.cpp
          thread_pool_test.cpp
          tiled_grid_test.cpp
  LIBS testbed::slam testbed_slam_synthetic)

# trajectory evaluation (association, SE(2) alignment, ATE, relative errors).
target_sources(testbed_slam PRIVATE trajectory_eval.cpp)
testbed_add_test(trajectory_eval_tests
  SOURCES trajectory_eval_test.cpp
  LIBS testbed::slam)
# map accuracy against a ground-truth grid (precision, recall, free agreement).
target_sources(testbed_slam PRIVATE map_accuracy.cpp)
testbed_add_test(map_accuracy_tests SOURCES map_accuracy_test.cpp LIBS testbed::slam)

# In a ThreadSanitizer build (-DTESTBED_SANITIZE=thread; tools/tsan-check makes one), label `tsan`
# runs each test binary of the filter whole, failing on the first report (ctest -L tsan). Besides
# the slam binaries, replay_tests (tests/) runs the filter on 2 threads over the CARMEN slice, and
# hal_core_tests the mapping loop read from another thread while it runs (hal::LiveMapping). The
# normal build does not change.
if(TESTBED_SANITIZE MATCHES "(^|,)thread(,|$)")
  foreach(t slam_tests trajectory_eval_tests map_accuracy_tests replay_tests hal_core_tests)
    add_test(NAME tsan.${t} COMMAND ${t} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(tsan.${t} PROPERTIES LABELS tsan TIMEOUT 1200 ENVIRONMENT
      "TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1;TESTBED_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
