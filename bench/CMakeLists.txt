# Google Benchmark programs: speed and memory targets live here, not in timed tests.

# depth image -> virtual scan.
add_executable(depth_to_scan_bench depth_to_scan_bench.cpp)
target_link_libraries(depth_to_scan_bench PRIVATE testbed::hal benchmark::benchmark testbed::flags)

# slam-filter: RBPF update time for 1, 10, 30, 100 particles.
add_executable(rbpf_bench rbpf_bench.cpp)
target_link_libraries(rbpf_bench PRIVATE testbed::slam testbed_slam_synthetic benchmark::benchmark testbed::flags)

# slam-filter: one scan match and one p(z | m, x) with each of the matcher's kernels.
add_executable(scan_match_bench scan_match_bench.cpp)
target_link_libraries(scan_match_bench PRIVATE testbed::slam testbed_slam_synthetic benchmark::benchmark testbed::flags)

# off-screen depth/color rendering of the restaurant scene, bands of rows, depth noise.
if(TESTBED_BUILD_SIM)
  add_executable(render_bench render_bench.cpp)
  target_link_libraries(render_bench PRIVATE testbed::sim benchmark::benchmark testbed::flags)
  target_compile_definitions(render_bench PRIVATE TESTBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# physics steps per second of the scenes, and a scenario second without rendering.
if(TESTBED_BUILD_SIM)
  add_executable(sim_physics_bench sim_physics_bench.cpp)
  target_link_libraries(sim_physics_bench PRIVATE testbed::sim benchmark::benchmark testbed::flags)
  target_compile_definitions(sim_physics_bench PRIVATE TESTBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
