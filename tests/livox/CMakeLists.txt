# Livox MID-360 protocol tests. The pure ones are LABEL core: cross-built, run under qemu.
irbl_add_test(test_livox_crc SOURCES crc_test.cpp LIBS irbl_hal_livox LABEL core)
irbl_add_test(test_livox_parser SOURCES parser_test.cpp LIBS irbl_hal_livox LABEL core)
irbl_add_test(test_livox_assembler SOURCES frame_assembler_test.cpp LIBS irbl_hal_livox LABEL core)
irbl_add_test(test_livox_control_frame SOURCES control_frame_test.cpp LIBS irbl_hal_livox LABEL core)
irbl_add_test(test_livox_roundtrip SOURCES roundtrip_property_test.cpp LIBS irbl_hal_livox LABEL property PROPERTY)
irbl_add_test(test_livox_fuzz_corpus SOURCES fuzz_corpus_test.cpp LIBS irbl_hal_livox LABEL core)
if(TARGET test_livox_fuzz_corpus)
  target_compile_definitions(test_livox_fuzz_corpus PRIVATE
    IRBL_LIVOX_CORPUS_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz/corpus/livox_packet")
endif()

# The fake MID-360's control port against Livox-SDK2's recorded requests, and its point re-encoding.
if(TARGET irbl_livox_fake_control)
  irbl_add_test(test_livox_fake_sensor_control SOURCES fake_sensor_control_test.cpp LIBS irbl_livox_fake_control LABEL unit)
  if(TARGET test_livox_fake_sensor_control)
    target_compile_definitions(test_livox_fake_sensor_control PRIVATE
      IRBL_SDK2_FRAMES="${CMAKE_CURRENT_SOURCE_DIR}/data/sdk2_handshake_frames.txt")
  endif()
endif()

# pcap replay + synthesiser (host only: libpcap is not in the cross sysroots)
find_package(nlohmann_json 3 QUIET CONFIG)
if(TARGET irbl_hal_replay_pcap AND TARGET nlohmann_json::nlohmann_json AND NOT CMAKE_CROSSCOMPILING)
  irbl_add_test(test_livox_pcap_replay SOURCES pcap_replay_test.cpp
                LIBS irbl_hal_replay_pcap nlohmann_json::nlohmann_json LABEL unit)
  target_compile_definitions(test_livox_pcap_replay PRIVATE IRBL_HIL_CAPTURES="${PROJECT_SOURCE_DIR}/hil/captures")
  # The capture's IMU integrates to its ground-truth trajectory; its udp_cnt starts again at every frame.
  irbl_add_test(test_livox_capture_imu SOURCES capture_imu_test.cpp
                LIBS irbl_hal_replay_pcap nlohmann_json::nlohmann_json LABEL unit)
  target_compile_definitions(test_livox_capture_imu PRIVATE IRBL_HIL_CAPTURES="${PROJECT_SOURCE_DIR}/hil/captures")
  if(TARGET irbl_livox_synth)
    irbl_add_test(test_livox_smooth_trajectory SOURCES smooth_trajectory_test.cpp LIBS irbl_livox_synth LABEL unit)
  endif()
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    # Independent oracle: the committed capture checked with Python struct + zlib only.
    add_test(NAME livox_capture_python_check
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/hil/captures/check_capture.py
                     ${PROJECT_SOURCE_DIR}/hil/captures/forest_flight.pcap ${PROJECT_SOURCE_DIR}/hil/captures/forest_flight.truth.json)
    set_tests_properties(livox_capture_python_check PROPERTIES LABELS unit)
  endif()
  if(TARGET irbl-lidar-synth)
    # The committed capture is what the current synthesiser makes (bit-exact, deterministic).
    add_test(NAME livox_capture_regenerates
             COMMAND ${CMAKE_COMMAND} -DSYNTH=$<TARGET_FILE:irbl-lidar-synth> -DCAPTURES=${PROJECT_SOURCE_DIR}/hil/captures
                     -DWORK=${CMAKE_BINARY_DIR}/livox_regen -P ${CMAKE_CURRENT_SOURCE_DIR}/regenerate_capture.cmake)
    set_tests_properties(livox_capture_regenerates PROPERTIES LABELS unit)
  endif()
endif()

# live receiver + control client on loopback, against the fake sensor (host only)
if(TARGET irbl_livox_fake_sensor AND TARGET nlohmann_json::nlohmann_json AND NOT CMAKE_CROSSCOMPILING)
  irbl_add_test(test_livox_live_loopback SOURCES live_loopback_test.cpp
                LIBS irbl_livox_fake_sensor irbl_hal_linux nlohmann_json::nlohmann_json LABEL unit TIMING_SUITES)
  target_compile_definitions(test_livox_live_loopback PRIVATE IRBL_HIL_CAPTURES="${PROJECT_SOURCE_DIR}/hil/captures")
  # The capture at full speed, once and ten times, into the receiver: nothing the kernel delivered is lost.
  irbl_add_test(test_livox_burst SOURCES burst_test.cpp
                LIBS irbl_hal_linux_livox irbl_hal_linux irbl_hal_replay_pcap nlohmann_json::nlohmann_json LABEL unit
                LOCK livox_burst_ports)
  target_compile_definitions(test_livox_burst PRIVATE IRBL_HIL_CAPTURES="${PROJECT_SOURCE_DIR}/hil/captures")
endif()

# Every Livox socket drops datagrams from another address than the sensor's (in a private network
# namespace; skipped without root or CAP_SYS_ADMIN).
if(TARGET irbl_hal_linux_livox AND NOT CMAKE_CROSSCOMPILING)
  irbl_add_test(test_livox_source_filter SOURCES source_filter_netns_test.cpp
                LIBS irbl_hal_linux_livox irbl_hal_linux LABEL unit)
  # Streaming to a multicast group: two consumers each receive every datagram.
  irbl_add_test(test_livox_multicast SOURCES multicast_netns_test.cpp
                LIBS irbl_hal_linux_livox irbl_hal_linux LABEL unit)
endif()

# tcpreplay -> veth -> network namespace -> live receiver (needs root; skipped otherwise).
# Labels e2e (make test-release runs it) and netns (ctest -L netns runs only these).
if(TARGET irbl-livox-listen AND NOT CMAKE_CROSSCOMPILING)
  foreach(mult 1 10 top)  # top: tcpreplay --topspeed
    add_test(NAME livox_netns_tcpreplay_${mult}x
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_tcpreplay_test.sh $<TARGET_FILE:irbl-livox-listen>
                     ${PROJECT_SOURCE_DIR}/hil/captures/forest_flight.pcap ${PROJECT_SOURCE_DIR}/hil/captures/forest_flight.truth.json
                     ${mult} ${CMAKE_BINARY_DIR}/livox_netns_${mult}x.json)
    set_tests_properties(livox_netns_tcpreplay_${mult}x PROPERTIES LABELS "e2e;netns" SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                         TIMEOUT 120)
  endforeach()
  # Ten passes as one stream at top speed: the kernel may drop (counted), the receiver loses nothing it got.
  add_test(NAME livox_netns_tcpreplay_top_10_passes
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_tcpreplay_test.sh $<TARGET_FILE:irbl-livox-listen>
                   ${PROJECT_SOURCE_DIR}/hil/captures/forest_flight.pcap ${PROJECT_SOURCE_DIR}/hil/captures/forest_flight.truth.json
                   top ${CMAKE_BINARY_DIR}/livox_netns_top_10_passes.json 10)
  set_tests_properties(livox_netns_tcpreplay_top_10_passes PROPERTIES LABELS "e2e;netns" SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                       TIMEOUT 120)
endif()

# Discovery without a default route, against a fake sensor that boots 5 s late (needs root).
if(TARGET irbl-livox-listen AND TARGET irbl-livox-fake-sensor AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME livox_netns_discovery_late_sensor
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_discovery_test.sh $<TARGET_FILE:irbl-livox-fake-sensor>
                   $<TARGET_FILE:irbl-livox-listen> ${PROJECT_SOURCE_DIR}/hil/captures/forest_flight.pcap
                   ${PROJECT_SOURCE_DIR}/hil/captures/forest_flight.truth.json 5 ${CMAKE_BINARY_DIR}/livox_netns_discovery.json)
  set_tests_properties(livox_netns_discovery_late_sensor PROPERTIES LABELS "e2e;netns" SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                       TIMEOUT 120)
endif()

# irbl-flight --hal replay end to end (real-time executive, ~2 s)
if(TARGET irbl-flight AND TARGET irbl_hal_replay_pcap AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME livox_flight_replay
           COMMAND ${CMAKE_COMMAND} -DFLIGHT=$<TARGET_FILE:irbl-flight> -DCAPTURES=${PROJECT_SOURCE_DIR}/hil/captures
                   -DWORK=${CMAKE_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/flight_replay_check.cmake)
  set_tests_properties(livox_flight_replay PROPERTIES LABELS e2e TIMEOUT 120)
endif()
