# Off-screen rendering: OSMesa context, depth/color, Xtion noise, ground-truth grid.
target_sources(testbed_sim PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/offscreen_renderer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/frustum_cull.cpp
  ${CMAKE_CURRENT_LIST_DIR}/depth_noise.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ground_truth_grid.cpp
  ${CMAKE_CURRENT_LIST_DIR}/depth_images.cpp
  ${CMAKE_CURRENT_LIST_DIR}/row_band.cpp
)

testbed_add_test(sim_render_offscreen_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/offscreen_renderer_test.cpp
  LIBS testbed::sim)

testbed_add_test(sim_render_depth_noise_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/depth_noise_test.cpp
  LIBS testbed::sim)

testbed_add_test(sim_render_ground_truth_grid_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/ground_truth_grid_test.cpp
  LIBS testbed::sim)

testbed_add_test(sim_render_ziggurat_normal_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/ziggurat_normal_test.cpp
  LIBS testbed::sim)

testbed_add_test(sim_render_row_band_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/row_band_test.cpp
  LIBS testbed::sim)

testbed_add_test(sim_render_depth_images_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/depth_images_test.cpp
  LIBS testbed::sim)
