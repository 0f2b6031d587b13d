add_executable(test_dds test_pubsub.cpp test_request_reply.cpp test_reader_events.cpp test_reader_loop.cpp test_deadline.cpp test_topics.cpp test_first_string_filter.cpp test_thread_id_cache.cpp)
target_link_libraries(test_dds PRIVATE comuros_testing GTest::gtest_main)
comuros_target_defaults(test_dds)
gtest_discover_tests(test_dds DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)
