# Real-device drivers behind the HAL interfaces: Kobuki base (serial), Xtion via OpenNI2.

# Device timestamps mapped to the robot clock, shared by the drivers (internal).
add_library(testbed_driver_common STATIC common/device_clock.cpp)
target_include_directories(testbed_driver_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(testbed_driver_common PUBLIC testbed::hal_device PRIVATE testbed::flags)

# testbed::kobuki — the Kobuki serial protocol, the serial-port driver (hal::Base + hal::Gyro) and the
# protocol emulator on a pseudo-terminal (fed through an interface, so no simulation dependency).
add_library(testbed_kobuki
  kobuki/kinematic_world.cpp
  kobuki/kobuki_base.cpp
  kobuki/kobuki_codec.cpp
  kobuki/kobuki_config.cpp
  kobuki/kobuki_emulator.cpp
  kobuki/kobuki_link.cpp
  kobuki/serial_port.cpp
)
add_library(testbed::kobuki ALIAS testbed_kobuki)
target_include_directories(testbed_kobuki PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(testbed_kobuki PUBLIC testbed::hal_device testbed_driver_common Threads::Threads
                      PRIVATE testbed::flags)

testbed_add_test(kobuki_tests
  SOURCES common/device_clock_test.cpp kobuki/kobuki_codec_test.cpp kobuki/kobuki_base_test.cpp
  LIBS testbed::kobuki)

# testbed::openni2 — depth cameras through OpenNI2 (Xtion PRO LIVE, `.oni` recordings, `Dummy`).
if(TESTBED_HAVE_OPENNI2)
  add_library(testbed_openni2
    openni2/openni2_camera.cpp
    openni2/openni2_config.cpp
    openni2/openni2_device.cpp
    openni2/openni2_modes.cpp
  )
  add_library(testbed::openni2 ALIAS testbed_openni2)
  target_include_directories(testbed_openni2 PUBLIC ${PROJECT_SOURCE_DIR})
  target_include_directories(testbed_openni2 SYSTEM PRIVATE ${OPENNI2_INCLUDE_DIR})
  target_link_libraries(testbed_openni2 PUBLIC testbed::hal_device testbed_driver_common
                        PRIVATE ${OPENNI2_LIBRARY} testbed::flags)

  testbed_add_test(openni2_tests
    SOURCES openni2/openni2_modes_test.cpp openni2/openni2_camera_test.cpp
    LIBS testbed::openni2)
endif()
