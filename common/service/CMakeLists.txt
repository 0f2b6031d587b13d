# Start/stop boilerplate shared by every executable.
add_library(comuros_service src/args.cpp src/service.cpp)
target_include_directories(comuros_service PUBLIC include)
target_link_libraries(comuros_service PUBLIC comuros_dds)
comuros_target_defaults(comuros_service)
