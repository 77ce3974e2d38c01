add_library(irbl_hal_replay STATIC capture_clock.cpp)
target_include_directories(irbl_hal_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_replay PUBLIC irbl_hal)
irbl_warnings(irbl_hal_replay)
add_subdirectory(candump)  # candump log reader/writer

# ---- Livox MID-360 pcap replay: libpcap reader/writer, UDP framing, replay source ---------------
find_library(IRBL_PCAP_LIBRARY pcap)
find_path(IRBL_PCAP_INCLUDE_DIR pcap/pcap.h)
if(IRBL_PCAP_LIBRARY AND IRBL_PCAP_INCLUDE_DIR AND TARGET irbl_hal_livox)
  add_library(irbl_hal_replay_pcap STATIC udp_frame.cpp pcap_file.cpp livox_pcap_replay.cpp)
  target_include_directories(irbl_hal_replay_pcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_include_directories(irbl_hal_replay_pcap SYSTEM PRIVATE ${IRBL_PCAP_INCLUDE_DIR})
  target_link_libraries(irbl_hal_replay_pcap PUBLIC irbl_hal_replay irbl_hal_livox PRIVATE ${IRBL_PCAP_LIBRARY})
  irbl_warnings(irbl_hal_replay_pcap)
endif()
