# comuros_perception: the simulated camera (renderer) and the OpenCV detector
# that turns its frames into Observations. No DDS, no threads: the simulated
# driver calls it per frame; tests call it on hand-made world snapshots.
add_library(comuros_perception STATIC src/camera.cpp src/palette.cpp src/config.cpp src/scene.cpp src/renderer.cpp
                                      src/detector.cpp src/localizer.cpp src/observer.cpp src/frame_writer.cpp src/image_files.cpp
                                      src/setup.cpp)
target_include_directories(comuros_perception PUBLIC include)
# No opencv_imgcodecs: image_files.h says why.
target_link_libraries(comuros_perception PUBLIC comuros_scenario comuros_idl Eigen3::Eigen opencv_core opencv_imgproc
                                                nlohmann_json::nlohmann_json PRIVATE JPEG::JPEG PNG::PNG spdlog::spdlog)
target_include_directories(comuros_perception SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
comuros_target_defaults(comuros_perception)
