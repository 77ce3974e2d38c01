# World and physics models for the simulator and SITL (as ArduPilot's libraries/SITL beside
# AP_HAL_SITL): worlds, their generators and spatial index, the simulated LiDAR and odometry, the
# traversability (tau) estimator and the vehicles. Host code that allocates; never on the flight path.
find_package(nlohmann_json 3 REQUIRED)
add_library(irbl_sim_models STATIC src/obstacle.cpp src/world_index.cpp src/world_json.cpp src/traversability_mc.cpp
                                   src/world_generators.cpp src/scale_layout.cpp src/lidar_sim.cpp src/ray_fan.cpp
                                   src/odometry_sim.cpp src/quadrotor_vehicle.cpp)
target_include_directories(irbl_sim_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_sim_models PUBLIC irbl_hal irbl_core Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
irbl_warnings(irbl_sim_models)
