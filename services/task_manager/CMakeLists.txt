# Journal records (Protobuf), generated at build time; generated code gets its own flags.
protobuf_generate_cpp(journal_proto_sources journal_proto_headers proto/journal.proto)
add_library(comuros_task_manager_journal_proto STATIC ${journal_proto_sources} ${journal_proto_headers})
target_include_directories(comuros_task_manager_journal_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(comuros_task_manager_journal_proto PUBLIC protobuf::libprotobuf)
target_compile_options(comuros_task_manager_journal_proto PRIVATE -w)
set_target_properties(comuros_task_manager_journal_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(comuros_task_manager
  src/mission.cpp
  src/plan_reader.cpp
  src/text_plan_reader.cpp
  src/robot_names.cpp
  src/plan_verifier.cpp
  src/input_checks.cpp
  src/belief.cpp
  src/watchdog.cpp
  src/history.cpp
  src/chat_log.cpp
  src/prompt.cpp
  src/text_prompt.cpp
  src/journal.cpp
  src/records.cpp
  src/planning_input.cpp
  src/planning_session.cpp
  src/brain.cpp
  src/robot_identity.cpp
  src/model_trouble.cpp
  src/task_manager.cpp)
target_include_directories(comuros_task_manager PUBLIC include)
target_link_libraries(comuros_task_manager PUBLIC comuros_dds comuros_scenario comuros_planning
                                                  comuros_task_manager_journal_proto)
# OpenSSL: the robot identity check hashes the agents' certificate subjects (robot_identity.h).
find_package(OpenSSL REQUIRED)
target_link_libraries(comuros_task_manager PRIVATE OpenSSL::Crypto)
comuros_target_defaults(comuros_task_manager)

add_executable(comuros-task-manager src/main.cpp)
target_link_libraries(comuros-task-manager PRIVATE comuros_task_manager comuros_service)
comuros_target_defaults(comuros-task-manager)
