# testbed::config — the one strict reader of the project's YAML files (config/yaml_fields.hpp):
# robot files (hal), their `sim:` sections, scenarios and profiles (sim), sweep specs (tools).
# Depends on testbed::hal_device (hal::ConfigEntry, the number grammar of hal/text_number.hpp) and
# yaml-cpp; the device level itself stays free of YAML.
add_library(testbed_config yaml_fields.cpp)
add_library(testbed::config ALIAS testbed_config)
target_include_directories(testbed_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(testbed_config PUBLIC testbed::hal_device yaml-cpp PRIVATE testbed::flags)
testbed_add_test(config_tests SOURCES yaml_fields_test.cpp LIBS testbed::config)
