# Robots: the world simulation and the simulated drivers (more below as they come).
add_subdirectory(perception)
add_subdirectory(formation)
add_subdirectory(world_sim)
add_subdirectory(driver_sim)
add_subdirectory(agent)
add_subdirectory(driver_example)
add_subdirectory(driver_ros2)
add_subdirectory(local_run)
