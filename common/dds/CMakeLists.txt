# Typed DDS facade over Fast DDS: participant, writer/reader, QoS profiles,
# topics, request/reply.
add_library(comuros_dds src/participant.cpp src/qos.cpp src/reader_loop.cpp src/names.cpp src/topics.cpp src/sample_checks.cpp
                        src/instance_writers.cpp src/reader_events.cpp src/writer_events.cpp
                        src/participant_events.cpp src/first_string_filter.cpp
                        src/thread_id_cache.cpp)
target_include_directories(comuros_dds PUBLIC include)
target_link_libraries(comuros_dds PUBLIC comuros_idl comuros_runtime fastrtps)
comuros_target_defaults(comuros_dds)
