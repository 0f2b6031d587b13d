# Camera perception: camera model, config, scene, renderer, detector, localizer,
# observer (frames with known ground truth: tolerance, relations, noise,
# occlusion, range) and the simulated driver's camera watcher. No DDS.
add_executable(test_perception test_camera.cpp test_config.cpp test_scene.cpp test_renderer.cpp test_detector.cpp
                               test_localizer.cpp test_observer.cpp test_frame_writer.cpp test_setup.cpp
                               test_camera_watcher.cpp test_image_files.cpp)
target_include_directories(test_perception PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# imgcodecs only to decode what image_files.h wrote.
target_link_libraries(test_perception PRIVATE comuros_perception comuros_driver_sim opencv_imgcodecs GTest::gtest_main)
comuros_target_defaults(test_perception)
gtest_discover_tests(test_perception DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
