# Process runtime: environment, clocks, logging, ids, data paths.
add_library(comuros_runtime src/env.cpp src/clock.cpp src/log.cpp src/ids.cpp src/paths.cpp src/work_queue.cpp src/heap_trim.cpp)
target_include_directories(comuros_runtime PUBLIC include)
target_link_libraries(comuros_runtime PUBLIC comuros_core spdlog::spdlog Threads::Threads)
target_compile_definitions(comuros_runtime PRIVATE COMUROS_DEFAULT_HOME="${COMUROS_DEFAULT_HOME}")
comuros_target_defaults(comuros_runtime)
