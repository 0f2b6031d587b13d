# Shared pieces of the `comuros bench` benchmarks: statistics, machine and
# process figures, tables, the token estimator, generated team scenarios and
# the original implementation's prompt (for comparison).
add_library(comuros_bench
  src/stats.cpp
  src/machine.cpp
  src/process_usage.cpp
  src/table.cpp
  src/tokens.cpp
  src/team_scenario.cpp
  src/original_prompt.cpp)
target_include_directories(comuros_bench PUBLIC include)
target_link_libraries(comuros_bench PUBLIC comuros_core comuros_task_manager)
# The build type is part of every result: Debug figures are not comparable.
target_compile_definitions(comuros_bench PRIVATE COMUROS_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
comuros_target_defaults(comuros_bench)
