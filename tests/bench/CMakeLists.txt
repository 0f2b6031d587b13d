# Benchmarks print figures; they are built with the tests but never run by ctest.
add_executable(bench_planner bench_planner.cpp)
target_link_libraries(bench_planner PRIVATE comuros_planning)
target_compile_definitions(bench_planner PRIVATE
  COMUROS_PLANNING_FIXTURES="${CMAKE_SOURCE_DIR}/tests/unit/planning/fixtures"
  COMUROS_ROBOT_TYPES="${CMAKE_SOURCE_DIR}/robots/types")
comuros_target_defaults(bench_planner)

# Smoke test of the `comuros bench` benchmarks (tiny sizes; fields and sane
# values, never timing thresholds). Starts processes: label integration.
add_executable(test_bench_smoke test_bench_smoke.cpp)
target_link_libraries(test_bench_smoke PRIVATE comuros_testing comuros_process GTest::gtest_main)
target_compile_definitions(test_bench_smoke PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                    COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_bench_smoke)
gtest_discover_tests(test_bench_smoke DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60 LABELS integration)
