# Gateway tests. test_gateway: units and providers in-process against the fake
# LLM server; test_gateway_process: the real gateway process and the real
# DDS client (and `comuros llm ask`) against the fake server.
if(NOT TARGET comuros_fake_llm)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/fake_llm ${CMAKE_BINARY_DIR}/tests/fake_llm)
endif()

add_executable(test_gateway
  test_model_spec.cpp test_routes.cpp test_gateway.cpp test_gateway_config.cpp test_json_schema.cpp
  test_retry_policy.cpp test_structured_output.cpp test_openai_provider.cpp test_ollama_provider.cpp
  test_router.cpp test_request_resend.cpp)
target_link_libraries(test_gateway PRIVATE comuros_gateway comuros_fake_llm comuros_testing GTest::gtest_main)
target_compile_definitions(test_gateway PRIVATE COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
comuros_target_defaults(test_gateway)
gtest_discover_tests(test_gateway DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

add_executable(test_gateway_process test_gateway_process.cpp test_llm_cli.cpp test_vision_route.cpp gateway_harness.cpp)
target_link_libraries(test_gateway_process PRIVATE comuros_gateway comuros_fake_llm comuros_testing comuros_process
                                                   comuros_driver_sim GTest::gtest_main)
target_compile_definitions(test_gateway_process PRIVATE COMUROS_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
                                                         COMUROS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(test_gateway_process comuros-llm-gateway comuros)
comuros_target_defaults(test_gateway_process)
gtest_discover_tests(test_gateway_process DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
