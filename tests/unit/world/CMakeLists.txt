# World model (no DDS), driver perception (no DDS), the newer robot kinds (world and
# driver in-process), world + drivers on DDS, and `comuros robot run` in-process.
add_executable(test_world test_world_model.cpp test_world_kinds.cpp test_perception.cpp test_driver_kinds.cpp
                          test_driver_dds.cpp test_robot_run.cpp test_world_teams.cpp test_formation.cpp
                          test_driver_formation.cpp test_disaster_kinds.cpp test_vision_check.cpp test_world_snapshot.cpp)
target_include_directories(test_world PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_world PRIVATE comuros_world comuros_world_node comuros_driver_sim comuros_local_run comuros_testing
                      GTest::gtest_main)
comuros_target_defaults(test_world)
gtest_discover_tests(test_world DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
target_compile_definitions(test_world PRIVATE COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(test_world PRIVATE comuros_formation)
