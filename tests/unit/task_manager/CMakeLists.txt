add_executable(test_task_manager test_mission.cpp test_plan_reader.cpp test_belief.cpp test_plan_verifier.cpp
               test_journal.cpp test_history.cpp test_text_plan_reader.cpp test_transcripts.cpp test_brain.cpp
               test_scenario_plans.cpp test_disaster_plans.cpp test_hostile_input.cpp test_brain_robots_away.cpp
               test_brain_given_up.cpp)
target_link_libraries(test_task_manager PRIVATE comuros_task_manager GTest::gtest_main)
target_compile_definitions(test_task_manager PRIVATE COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_task_manager)
gtest_discover_tests(test_task_manager)
