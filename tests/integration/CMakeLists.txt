# Whole-system tests: real executables as separate processes over DDS.
add_executable(test_mission test_hardware_experiment.cpp)
target_link_libraries(test_mission PRIVATE comuros_testing comuros_process comuros_scenario GTest::gtest_main)
target_compile_definitions(test_mission PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_mission)
gtest_discover_tests(test_mission DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 240 LABELS integration)

add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE comuros_testing comuros_process GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin" COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_cli)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 240 LABELS integration)
# The task manager killed (SIGKILL) mid-mission and restarted on its journal.
add_executable(test_task_manager_restart test_task_manager_restart.cpp)
target_link_libraries(test_task_manager_restart PRIVATE comuros_testing comuros_process GTest::gtest_main)
target_compile_definitions(test_task_manager_restart PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                             COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_task_manager_restart)
gtest_discover_tests(test_task_manager_restart DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 240 LABELS integration)
# The paper's scenarios and their variants through `comuros demo`.
add_executable(test_scenarios test_scenarios.cpp)
target_link_libraries(test_scenarios PRIVATE comuros_testing comuros_process comuros_scenario GTest::gtest_main)
target_compile_definitions(test_scenarios PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin" COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_scenarios)
gtest_discover_tests(test_scenarios DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 240 LABELS integration)
# DDS-Security: identities from deploy/security/make-identities.sh, secured mission, outsiders, impostor.
add_executable(test_security test_security.cpp)
target_link_libraries(test_security PRIVATE comuros_testing comuros_process comuros_task_manager GTest::gtest_main)
target_compile_definitions(test_security PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin" COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_security)
gtest_discover_tests(test_security DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300 LABELS integration)
# Network namespaces + veth per host, a robot's link cut mid-mission (needs root).
add_executable(test_multihost test_multihost.cpp)
target_link_libraries(test_multihost PRIVATE comuros_testing comuros_process GTest::gtest_main)
target_compile_definitions(test_multihost PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin" COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_multihost)
gtest_discover_tests(test_multihost DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 150 LABELS integration RUN_SERIAL TRUE
                     SKIP_REGULAR_EXPRESSION "SKIPPED:")
# The disaster-relief simulation and its re-prioritisation variant through `comuros demo`.
add_executable(test_disaster_relief test_disaster_relief.cpp)
target_link_libraries(test_disaster_relief PRIVATE comuros_testing comuros_process comuros_scenario GTest::gtest_main)
target_compile_definitions(test_disaster_relief PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin" COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_disaster_relief)
gtest_discover_tests(test_disaster_relief DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 240 LABELS integration)
# comuros launch on deploy/compose.yaml: the mission, restarts, clean stops.
add_executable(test_launch test_launch.cpp)
target_link_libraries(test_launch PRIVATE comuros_testing comuros_process nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_launch PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin" COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_launch)
gtest_discover_tests(test_launch DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300 LABELS integration)
# comuros record / play: scripted samples recorded, played into another domain, same order and timing.
add_executable(test_record test_record.cpp)
target_link_libraries(test_record PRIVATE comuros_testing comuros_process comuros_record GTest::gtest_main)
target_compile_definitions(test_record PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin" COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_record)
gtest_discover_tests(test_record DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS integration)
# Bad models during a whole mission: every route of the real gateway goes to
# the fake provider; one injected fault per test (docs/reliability.md).
if(NOT TARGET comuros_fake_llm)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/fake_llm ${CMAKE_BINARY_DIR}/tests/fake_llm)
endif()
add_executable(test_bad_models test_bad_models.cpp)
target_link_libraries(test_bad_models PRIVATE comuros_testing comuros_process comuros_scenario comuros_fake_llm comuros_gateway
                                              GTest::gtest_main)
target_compile_definitions(test_bad_models PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin" COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_bad_models)
gtest_discover_tests(test_bad_models DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 240 LABELS integration)
# Crashes: each process of the mission killed (SIGKILL) at a seeded random moment and restarted (crash_run.h).
add_executable(test_crash test_crash.cpp)
target_link_libraries(test_crash PRIVATE comuros_testing comuros_process comuros_scenario GTest::gtest_main)
target_compile_definitions(test_crash PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin" COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_crash)
gtest_discover_tests(test_crash DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS integration)
# comuros soak: a minute of mission rounds with faults (nothing stuck), and a frozen world (stuck, detected).
add_executable(test_soak test_soak.cpp)
target_link_libraries(test_soak PRIVATE comuros_testing comuros_process comuros_scenario nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_soak PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin" COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_soak)
gtest_discover_tests(test_soak DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 100 LABELS integration)
