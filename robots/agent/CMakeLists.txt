# comuros_agent: the robot agent's sandbox, program checks, runner, prompt and
# agent logic (unit-testable without DDS), plus its DDS wiring.
# The static program checks alone (Lua, no DDS): also what the fuzz target links.
add_library(comuros_agent_program_check STATIC src/program_check.cpp)
target_include_directories(comuros_agent_program_check PUBLIC include)
target_link_libraries(comuros_agent_program_check PUBLIC comuros_core PkgConfig::LUA)
comuros_target_defaults(comuros_agent_program_check)

add_library(comuros_agent STATIC
  src/primitives.cpp
  src/sandbox.cpp
  src/runner.cpp
  src/prompt.cpp
  src/command_run.cpp
  src/agent.cpp
  src/dds_agent.cpp
)
target_include_directories(comuros_agent PUBLIC include)
target_link_libraries(comuros_agent PUBLIC comuros_agent_program_check comuros_service comuros_scenario PkgConfig::LUA)
comuros_target_defaults(comuros_agent)

add_executable(comuros-robot-agent main.cpp)
target_link_libraries(comuros-robot-agent PRIVATE comuros_agent)
comuros_target_defaults(comuros-robot-agent)
