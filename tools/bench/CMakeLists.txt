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

# The raw DDS baseline of `comuros bench scale`: a bare participant per
# process, linking only the DDS facade (as little start-up work as DDS needs).
add_library(comuros_bench_peer_topics INTERFACE)
target_include_directories(comuros_bench_peer_topics INTERFACE peer/include)
target_link_libraries(comuros_bench_peer_topics INTERFACE comuros_dds)
add_executable(comuros-bench-peer peer/dds_peer.cpp)
target_link_libraries(comuros-bench-peer PRIVATE comuros_bench_peer_topics comuros_service)
comuros_target_defaults(comuros-bench-peer)
