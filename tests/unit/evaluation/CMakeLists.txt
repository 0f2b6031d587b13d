# The fake provider is shared with the gateway tests: added once by whichever folder comes first.
if(NOT TARGET comuros_fake_llm)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/fake_llm ${CMAKE_BINARY_DIR}/tests/fake_llm)
endif()
add_executable(test_evaluation test_metrics.cpp test_ground_truth.cpp test_scenario_check.cpp test_original_configs.cpp
               test_harness.cpp)
target_link_libraries(test_evaluation PRIVATE comuros_evaluation comuros_fake_llm opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(test_evaluation PRIVATE COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_evaluation)
gtest_discover_tests(test_evaluation)
