# comuros_formation: formation geometry and the leader-follower control law
# (Eigen). No DDS, no threads: the simulated driver runs it per world state.
add_library(comuros_formation STATIC src/formation.cpp)
target_include_directories(comuros_formation PUBLIC include)
target_link_libraries(comuros_formation PUBLIC comuros_scenario Eigen3::Eigen)
comuros_target_defaults(comuros_formation)
