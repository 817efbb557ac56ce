# testbed::sim — MuJoCo scene, off-screen OSMesa rendering, simulated sensors; implements the HAL.
find_package(mujoco REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(testbed_sim)
add_library(testbed::sim ALIAS testbed_sim)
target_include_directories(testbed_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(testbed_sim
  PUBLIC testbed::hal_device mujoco::mujoco
  PRIVATE testbed::config
  PRIVATE PkgConfig::OSMESA ${OpenCV_LIBS} testbed::flags)

# Sources are split by owner/concept: the world (physics, robot, sensors, scenarios) and the renderer.
include(world.cmake)
include(render/render.cmake)
