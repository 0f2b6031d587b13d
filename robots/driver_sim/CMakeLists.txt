# comuros_driver_sim: the simulated driver of one robot. The primitives run over
# a WorldPort (driver.h, testable without DDS); node.h wires it to DDS.
add_library(comuros_driver_sim STATIC src/port.cpp src/perception.cpp src/camera_watcher.cpp src/driver.cpp
                                      src/formation_motion.cpp src/vision_check.cpp src/node.cpp)
target_include_directories(comuros_driver_sim PUBLIC include)
target_link_libraries(comuros_driver_sim PUBLIC comuros_scenario comuros_dds comuros_perception comuros_formation
                                         PRIVATE comuros_gateway)
comuros_target_defaults(comuros_driver_sim)

add_executable(comuros-driver-sim src/main.cpp)
target_link_libraries(comuros-driver-sim PRIVATE comuros_driver_sim comuros_service)
comuros_target_defaults(comuros-driver-sim)
