# comuros record / comuros play: DDS topics to a Protobuf-framed file and back
# (tools/comuros's cmd_record.cpp and cmd_play.cpp are the commands).
protobuf_generate_cpp(recording_proto_sources recording_proto_headers proto/recording.proto)
add_library(comuros_recording_proto STATIC ${recording_proto_sources} ${recording_proto_headers})
target_include_directories(comuros_recording_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(comuros_recording_proto PUBLIC protobuf::libprotobuf)
target_compile_options(comuros_recording_proto PRIVATE -w)
set_target_properties(comuros_recording_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(comuros_record src/topic_registry.cpp src/recording_file.cpp src/recorder.cpp src/player.cpp)
target_include_directories(comuros_record PUBLIC include)
target_link_libraries(comuros_record PUBLIC comuros_dds comuros_recording_proto)
comuros_target_defaults(comuros_record)
