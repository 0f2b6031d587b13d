# comuros_world: the world model (pure C++ with Eigen, no DDS).
add_library(comuros_world STATIC src/world.cpp src/snapshot_file.cpp)
target_include_directories(comuros_world PUBLIC include)
target_link_libraries(comuros_world PUBLIC comuros_scenario Eigen3::Eigen)
comuros_target_defaults(comuros_world)

# comuros_world_node: the model on DDS (world state, world command/reply), and
# LocalWorld: the same loop in-process without DDS (comuros robot run).
add_library(comuros_world_node STATIC src/node.cpp src/local_world.cpp)
target_link_libraries(comuros_world_node PUBLIC comuros_world comuros_dds)
comuros_target_defaults(comuros_world_node)

add_executable(comuros-world-sim src/main.cpp)
target_link_libraries(comuros-world-sim PRIVATE comuros_world_node comuros_service)
comuros_target_defaults(comuros-world-sim)
