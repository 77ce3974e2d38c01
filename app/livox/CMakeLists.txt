# Livox MID-360 tools (issue #8): capture synthesiser, capture recorder, fake sensor.
if(TARGET irbl_hal_replay_pcap AND TARGET irbl_hal_sim)
  add_library(irbl_livox_synth STATIC lidar_synth.cpp trajectory_csv.cpp)
  target_include_directories(irbl_livox_synth PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(irbl_livox_synth PUBLIC irbl_hal_replay_pcap irbl_hal_sim Eigen3::Eigen
                                         PRIVATE nlohmann_json::nlohmann_json)
  irbl_warnings(irbl_livox_synth)

  add_executable(irbl-lidar-synth lidar_synth_main.cpp)
  target_link_libraries(irbl-lidar-synth PRIVATE irbl_livox_synth CLI11::CLI11)
  irbl_warnings(irbl-lidar-synth)
  install(TARGETS irbl-lidar-synth RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
