# Livox MID-360 tools: capture synthesiser, capture recorder, fake sensor.
# The fake sensor's control-port state machine and point re-encoding are pure (no sockets).
if(TARGET irbl_hal_livox)
  add_library(irbl_livox_fake_control STATIC fake_sensor_control.cpp fake_sensor_points.cpp)
  target_include_directories(irbl_livox_fake_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(irbl_livox_fake_control PUBLIC irbl_hal_livox)
  irbl_warnings(irbl_livox_fake_control)
endif()

if(TARGET irbl_hal_replay_pcap AND TARGET irbl_sim_models)
  add_library(irbl_livox_synth STATIC lidar_synth.cpp smooth_trajectory.cpp trajectory_csv.cpp)
  target_include_directories(irbl_livox_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(irbl_livox_synth PUBLIC irbl_hal_replay_pcap irbl_sim_models Eigen3::Eigen
                                         PRIVATE nlohmann_json::nlohmann_json)
  irbl_warnings(irbl_livox_synth)

  add_executable(irbl-lidar-synth lidar_synth_main.cpp)
  target_link_libraries(irbl-lidar-synth PRIVATE irbl_livox_synth CLI11::CLI11)
  irbl_warnings(irbl-lidar-synth)
  install(TARGETS irbl-lidar-synth RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(TARGET irbl_hal_replay_pcap AND TARGET irbl_hal_linux_livox)
  add_library(irbl_livox_fake_sensor STATIC fake_sensor.cpp)
  target_include_directories(irbl_livox_fake_sensor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(irbl_livox_fake_sensor PUBLIC irbl_livox_fake_control irbl_hal_linux_livox irbl_hal_replay_pcap
                                               Threads::Threads)
  irbl_warnings(irbl_livox_fake_sensor)

  add_executable(irbl-livox-fake-sensor fake_sensor_main.cpp)
  target_link_libraries(irbl-livox-fake-sensor PRIVATE irbl_livox_fake_sensor CLI11::CLI11)
  irbl_warnings(irbl-livox-fake-sensor)

  add_executable(irbl-livox-listen listen_main.cpp)
  target_link_libraries(irbl-livox-listen PRIVATE irbl_hal_linux_livox irbl_hal_linux irbl_hal_replay_pcap CLI11::CLI11
                                                  nlohmann_json::nlohmann_json)
  irbl_warnings(irbl-livox-listen)

  add_executable(irbl-capture capture_main.cpp)
  target_include_directories(irbl-capture SYSTEM PRIVATE ${IRBL_PCAP_INCLUDE_DIR})
  target_link_libraries(irbl-capture PRIVATE CLI11::CLI11 ${IRBL_PCAP_LIBRARY})
  irbl_warnings(irbl-capture)
  install(TARGETS irbl-livox-fake-sensor irbl-livox-listen irbl-capture RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
