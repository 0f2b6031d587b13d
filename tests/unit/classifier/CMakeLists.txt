add_executable(test_classifier test_burst_filter.cpp test_decision.cpp test_raw_event_check.cpp
               test_classifier_restart.cpp)
target_link_libraries(test_classifier PRIVATE comuros_event_classifier comuros_testing GTest::gtest_main)
target_compile_definitions(test_classifier PRIVATE COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_classifier)
gtest_discover_tests(test_classifier)
