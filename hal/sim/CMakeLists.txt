# Simulated world and sensors. Links core headers only (not irbl_core), so its tests build while
# core modules are being written; executables link irbl_core next to it.
find_package(nlohmann_json 3 REQUIRED)
add_library(irbl_hal_sim STATIC sim_clock.cpp lockstep_executive.cpp obstacle.cpp world_index.cpp world_json.cpp
                                traversability_mc.cpp world_generators.cpp scale_layout.cpp lidar_sim.cpp ray_fan.cpp
                                odometry_sim.cpp)
target_include_directories(irbl_hal_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/hal/include
                                               ${PROJECT_SOURCE_DIR}/core/include)
target_link_libraries(irbl_hal_sim PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
irbl_warnings(irbl_hal_sim)
