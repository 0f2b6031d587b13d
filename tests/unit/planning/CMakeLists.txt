# Unit tests of comuros_planning (the builtin offline planner).
include(GoogleTest)
add_executable(test_planning
  test_facts.cpp
  test_domain.cpp
  test_text.cpp
  test_command_parser.cpp
  test_verbs.cpp
  test_grounding.cpp
  test_search.cpp
  test_relevance.cpp
  test_partial_order.cpp
  test_builtin_plan.cpp
  test_program_writer.cpp
  test_event_relevance.cpp
  test_errors.cpp
  test_plan_check.cpp
  test_references.cpp
  test_standing_orders.cpp
)
target_link_libraries(test_planning PRIVATE comuros_planning GTest::gtest_main)
target_compile_definitions(test_planning PRIVATE
  COMUROS_PLANNING_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  COMUROS_ROBOT_TYPES="${CMAKE_SOURCE_DIR}/robots/types")
comuros_target_defaults(test_planning)
gtest_discover_tests(test_planning)
