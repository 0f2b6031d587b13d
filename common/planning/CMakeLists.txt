# comuros_planning: the builtin offline "model" (symbolic planner, step builder,
# Lua program writer, event relevance) used when no LLM is available.
add_library(comuros_planning STATIC
  src/json_access.cpp
  src/facts.cpp
  src/domain.cpp
  src/world.cpp
  src/text.cpp
  src/command_parser.cpp
  src/verbs.cpp
  src/grounding.cpp
  src/heuristic.cpp
  src/relevance.cpp
  src/search.cpp
  src/partial_order.cpp
  src/step_builder.cpp
  src/diagnosis.cpp
  src/planner.cpp
  src/standing_orders.cpp
  src/program_writer.cpp
  src/event_relevance.cpp
  src/plan_check.cpp
  src/references.cpp
)
target_include_directories(comuros_planning PUBLIC include PRIVATE src)
target_link_libraries(comuros_planning PUBLIC comuros_core nlohmann_json::nlohmann_json)
target_compile_features(comuros_planning PUBLIC cxx_std_20)
comuros_target_defaults(comuros_planning)
