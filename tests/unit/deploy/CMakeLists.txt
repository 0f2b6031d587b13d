# Deployment: compose file, comuros launch's library, DDS profiles.

# `docker-compose config` accepts deploy/compose.yaml (Debian's docker-compose,
# deploy/packages/deploy.txt) and renders the services this project promises.
add_test(NAME deploy_compose_config
         COMMAND ${CMAKE_COMMAND} -DCOMPOSE_FILE=${CMAKE_SOURCE_DIR}/deploy/compose.yaml
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compose_config.cmake)
set_tests_properties(deploy_compose_config PROPERTIES TIMEOUT 60 LABELS unit)

add_executable(test_launch_config test_compose.cpp test_text_forms.cpp test_restart.cpp test_deploy_compose.cpp)
target_link_libraries(test_launch_config PRIVATE comuros_launch comuros_scenario GTest::gtest_main)
target_compile_definitions(test_launch_config PRIVATE COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                      COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
comuros_target_defaults(test_launch_config)
# It checks that every compose command is an executable of this build.
add_dependencies(test_launch_config comuros-world-sim comuros-llm-gateway comuros-event-classifier comuros-task-manager
                 comuros-chat comuros-driver-sim comuros-robot-agent)
gtest_discover_tests(test_launch_config DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60 LABELS unit)

add_executable(test_supervisor test_supervisor.cpp)
target_link_libraries(test_supervisor PRIVATE comuros_launch GTest::gtest_main)
comuros_target_defaults(test_supervisor)
gtest_discover_tests(test_supervisor DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60 LABELS unit)

# Two processes exchange a sample through each profile of deploy/dds/.
add_executable(comuros-dds-probe dds_probe.cpp)
target_link_libraries(comuros-dds-probe PRIVATE comuros_dds comuros_service nlohmann_json::nlohmann_json)
comuros_target_defaults(comuros-dds-probe)
add_executable(test_dds_profiles test_dds_profiles.cpp)
target_link_libraries(test_dds_profiles PRIVATE comuros_testing comuros_process nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_dds_profiles PRIVATE COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                     COMUROS_PROBE="$<TARGET_FILE:comuros-dds-probe>")
add_dependencies(test_dds_profiles comuros-dds-probe)
comuros_target_defaults(test_dds_profiles)
gtest_discover_tests(test_dds_profiles DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS integration)
