# The flight stack (pipeline + rate-group tasks on any hal::Scheduler), the fault specs and the
# SITL backend: the flight binary and the lockstep failsafe tests link the same code.
# The SITL's ESC bus is the robot's DroneCAN bus (irbl_hal_linux_can, no OS headers in its logic)
# over an in-process transport (sitl_can.cpp).
add_library(irbl_flight_stack STATIC cpu_hog.cpp flight_stack.cpp fault_spec.cpp lockstep_flight.cpp sim_backend.cpp
                                      sitl_can.cpp sitl_links.cpp sitl_world.cpp)
target_include_directories(irbl_flight_stack PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irbl_flight_stack PUBLIC irbl_flight_config irbl_app_common irbl_hal_sim irbl_sim_models irbl_hal_livox irbl_hal_odometry_udp
                                        irbl_hal_linux_can irbl_hal_dronecan irbl_core nlohmann_json::nlohmann_json Threads::Threads)
irbl_warnings(irbl_flight_stack)

# irbl-flight: the flight binary (RT or lockstep executive + per-robot pipeline on a HAL backend).
add_executable(irbl-flight flight_main.cpp)
target_include_directories(irbl-flight PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# irbl_alloc_count: the replaced operator new behind the report's allocations after init.
target_link_libraries(irbl-flight PRIVATE irbl_alloc_count irbl_flight_stack irbl_hal_linux nlohmann_json::nlohmann_json
                                          Threads::Threads)
irbl_warnings(irbl-flight)
install(TARGETS irbl-flight RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---- preflight self-test (--preflight) and systemd notify/watchdog --------------------------------
add_library(irbl_flight_deploy STATIC preflight/preflight.cpp preflight/preflight_rt.cpp preflight/preflight_lidar.cpp
                                      preflight/preflight_can.cpp preflight/preflight_system.cpp
                                      preflight/preflight_inputs.cpp preflight/net_link.cpp sd_notify.cpp)
target_include_directories(irbl_flight_deploy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The LiDAR discovery row uses the flight binary's own control client; odom_auth its key reader.
target_link_libraries(irbl_flight_deploy PUBLIC irbl_flight_config irbl_hal_linux_livox irbl_hal_linux_odometry
                      Threads::Threads)
if(TARGET irbl_hal_odometry_auth)
  target_compile_definitions(irbl_flight_deploy PRIVATE IRBL_HAVE_ODOMETRY_AUTH=1)
endif()
irbl_warnings(irbl_flight_deploy)
target_link_libraries(irbl-flight PRIVATE irbl_flight_deploy)
# --hal replay: MID-360 capture + ground-truth trajectory, open loop.
if(TARGET irbl_hal_replay_pcap)
  target_sources(irbl-flight PRIVATE pcap_replay_backend.cpp ${PROJECT_SOURCE_DIR}/app/livox/trajectory_csv.cpp)
  target_include_directories(irbl-flight PRIVATE ${PROJECT_SOURCE_DIR}/app/livox)
  target_link_libraries(irbl-flight PRIVATE irbl_hal_replay_pcap)
  target_compile_definitions(irbl-flight PRIVATE IRBL_FLIGHT_HAS_PCAP_REPLAY=1)
endif()
# --hal replay --rosbag: only when hal/ros found Debian's ROS 1 packages.
if(TARGET irbl_hal_ros_io)
  target_sources(irbl-flight PRIVATE rosbag_backend.cpp)
  target_link_libraries(irbl-flight PRIVATE irbl_hal_ros_io)
  target_compile_definitions(irbl-flight PRIVATE IRBL_HAVE_ROS=1)
endif()
# --hal linux: the real drivers (Livox receiver, UDP odometry, DroneCAN over SocketCAN).
if(TARGET irbl_hal_linux_livox AND TARGET irbl_hal_linux_odometry AND TARGET irbl_hal_linux_can)
  # The LiDAR link (config -> control client + receiver, bring-up, report) on its own for tests.
  add_library(irbl_flight_lidar STATIC lidar_link.cpp)
  target_include_directories(irbl_flight_lidar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(irbl_flight_lidar PUBLIC irbl_flight_config irbl_hal_linux_livox nlohmann_json::nlohmann_json)
  irbl_warnings(irbl_flight_lidar)
  target_sources(irbl-flight PRIVATE linux_backend.cpp)
  target_link_libraries(irbl-flight PRIVATE irbl_flight_lidar irbl_hal_linux_livox irbl_hal_linux_odometry irbl_hal_linux_can)
  target_compile_definitions(irbl-flight PRIVATE IRBL_FLIGHT_HAS_LINUX_DRIVERS=1)
endif()
