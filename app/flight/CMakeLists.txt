# irbl-flight: the flight binary (RT executive + per-robot pipeline on a HAL backend).
add_executable(irbl-flight flight_main.cpp sim_backend.cpp sitl_world.cpp rt_alloc_counter.cpp)
target_include_directories(irbl-flight PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/app/simulator)
target_link_libraries(irbl-flight PRIVATE irbl_flight_config irbl_app_common irbl_hal_linux irbl_hal_sim irbl_core
                                  nlohmann_json::nlohmann_json Threads::Threads)
irbl_warnings(irbl-flight)
install(TARGETS irbl-flight RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# --hal replay --rosbag (issue #11): only when hal/ros found Debian's ROS 1 packages.
if(TARGET irbl_hal_ros_io)
  target_sources(irbl-flight PRIVATE rosbag_backend.cpp)
  target_link_libraries(irbl-flight PRIVATE irbl_hal_ros_io)
  target_compile_definitions(irbl-flight PRIVATE IRBL_HAVE_ROS=1)
endif()
