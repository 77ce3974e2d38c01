# Simulator world, sensors and metrics (host-only unit tests).
find_package(nlohmann_json 3 REQUIRED)
irbl_add_test(test_sim_world SOURCES world_test.cpp generator_test.cpp LIBS irbl_hal_sim LABEL unit)
irbl_add_test(test_sim_sensors SOURCES lidar_test.cpp odometry_test.cpp neighbour_sensing_test.cpp
  LIBS irbl_hal_sim irbl_core_estimation irbl_core_support LABEL unit)
if(TARGET irbl_sim_metrics)
  irbl_add_test(test_sim_metrics SOURCES metrics_test.cpp LIBS irbl_sim_metrics nlohmann_json::nlohmann_json LABEL unit)
endif()
