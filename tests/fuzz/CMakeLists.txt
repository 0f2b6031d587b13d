# libFuzzer targets (configure with -DCOMUROS_FUZZ=ON and clang; see
# docs/reliability.md). Each target fuzzes one real entry point; its seeds and
# the regression inputs of crashes already fixed live in tests/fuzz/<name>/.
# tools/run-fuzz.sh builds and runs them; `comuros fuzz NAME` runs one longer.
add_custom_target(comuros_fuzz)

# comuros_add_fuzzer(NAME SOURCE LIBRARIES...) -> executable comuros-fuzz-NAME
function(comuros_add_fuzzer name source)
  add_executable(comuros-fuzz-${name} ${source})
  target_include_directories(comuros-fuzz-${name} PRIVATE src)
  target_link_libraries(comuros-fuzz-${name} PRIVATE ${ARGN})
  target_link_options(comuros-fuzz-${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(comuros-fuzz-${name} PRIVATE COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  comuros_target_defaults(comuros-fuzz-${name})
  add_dependencies(comuros_fuzz comuros-fuzz-${name})
endfunction()

comuros_add_fuzzer(plan_validator src/fuzz_plan_validator.cpp comuros_task_manager)
comuros_add_fuzzer(text_plan src/fuzz_text_plan.cpp comuros_task_manager)
comuros_add_fuzzer(scenario src/fuzz_scenario.cpp comuros_scenario)
comuros_add_fuzzer(program_check src/fuzz_program_check.cpp comuros_agent_program_check)
