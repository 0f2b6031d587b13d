# comuros launch: a Docker Compose file run as local processes (tools/comuros's
# cmd_launch.cpp is the command; this library is everything behind it).
find_package(yaml-cpp REQUIRED)
add_library(comuros_launch
  src/interpolate.cpp
  src/dotenv.cpp
  src/variables.cpp
  src/shell_words.cpp
  src/durations.cpp
  src/compose.cpp
  src/restart.cpp
  src/program.cpp
  src/child_process.cpp
  src/output_prefixer.cpp
  src/readiness.cpp
  src/supervisor.cpp)
target_include_directories(comuros_launch PUBLIC include)
target_link_libraries(comuros_launch PUBLIC comuros_core comuros_dds PRIVATE yaml-cpp)
comuros_target_defaults(comuros_launch)
