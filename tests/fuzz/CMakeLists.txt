# Fuzz targets: one per decoder of outside bytes (sensor datagrams, CAN frames, config and world
# files, captures, logs). Each fuzz_<what>.cpp defines LLVMFuzzerTestOneInput; its seed corpus is
# corpus/<what>/ and its libFuzzer dictionary, where the format has tokens, dict/<what>.dict.
#  - IRBL_BUILD_FUZZERS (clang, build/fuzz): fuzz_<what>, a libFuzzer binary with ASan + UBSan;
#    the library under test is compiled with coverage feedback (fuzzer-no-link) too.
#  - otherwise, in every native build: fuzz_<what>_replay runs the corpus through the same entry
#    point (replay_main.cpp), as the ctest fuzz_<what>_corpus (LABEL unit).
#  - IRBL_FUZZ_COVERAGE (clang): the replays and the libraries under test carry llvm-cov
#    instrumentation; scripts/fuzz.sh measures the final corpus with them.
# make fuzz-build / fuzz-smoke / fuzz drive the fuzzers (scripts/fuzz.sh).
if(CMAKE_CROSSCOMPILING)
  return()  # host tools: the cross builds run the decoders' unit tests under qemu instead
endif()

# Undefined behaviour aborts (-fno-sanitize-recover): a report alone would let a run pass. No vptr
# check: the decoders are RT code without RTTI (irbl_rt_code), see the top-level CMakeLists.txt.
set(IRBL_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined)
set(IRBL_FUZZ_PROFILE -fprofile-instr-generate -fcoverage-mapping)

add_custom_target(fuzzers)       # every libFuzzer binary (build/fuzz)
add_custom_target(fuzz_replays)  # every corpus replay

# Compile flags for a library under test, once per library (several targets share one).
function(irbl_fuzz_instrument lib)
  get_target_property(done ${lib} IRBL_FUZZ_INSTRUMENTED)
  if(done)
    return()
  endif()
  set_target_properties(${lib} PROPERTIES IRBL_FUZZ_INSTRUMENTED ON)
  if(IRBL_BUILD_FUZZERS)
    target_compile_options(${lib} PRIVATE -g -fsanitize=fuzzer-no-link ${IRBL_FUZZ_SANITIZERS})
  elseif(IRBL_FUZZ_COVERAGE)
    target_compile_options(${lib} PRIVATE ${IRBL_FUZZ_PROFILE})
  endif()
endfunction()

# irbl_fuzz_target(<what> UNDER_TEST <library> ... COVERS <source> ... [LIBS <library> ...]):
# COVERS are the decoder's sources (from the top of the tree) whose line and branch coverage
# scripts/fuzz.sh reports. Skipped when a library is not configured (e.g. no libpcap, no apps).
# Every configured target is listed in <build>/fuzz-targets.txt: "<what> <covered sources>".
function(irbl_fuzz_target what)
  cmake_parse_arguments(F "" "" "UNDER_TEST;LIBS;COVERS" ${ARGN})
  foreach(lib ${F_UNDER_TEST} ${F_LIBS})
    if(NOT TARGET ${lib})
      message(STATUS "fuzz_${what}: skipped (no ${lib} in this build)")
      return()
    endif()
  endforeach()
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${what}.cpp)
  foreach(lib ${F_UNDER_TEST})
    irbl_fuzz_instrument(${lib})
  endforeach()
  if(IRBL_BUILD_FUZZERS)
    set(exe fuzz_${what})
    add_executable(${exe} ${src})
    target_compile_options(${exe} PRIVATE -g -fsanitize=fuzzer ${IRBL_FUZZ_SANITIZERS})
    target_link_options(${exe} PRIVATE -fsanitize=fuzzer ${IRBL_FUZZ_SANITIZERS})
    add_dependencies(fuzzers ${exe})
  else()
    set(exe fuzz_${what}_replay)
    add_executable(${exe} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    if(IRBL_FUZZ_COVERAGE)
      target_compile_options(${exe} PRIVATE ${IRBL_FUZZ_PROFILE})
      target_link_options(${exe} PRIVATE -fprofile-instr-generate)
    endif()
    add_dependencies(fuzz_replays ${exe})
    if(IRBL_BUILD_TESTS)
      add_test(NAME fuzz_${what}_corpus COMMAND ${exe} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${what})
      set_tests_properties(fuzz_${what}_corpus PROPERTIES LABELS unit TIMEOUT 120)
    endif()
  endif()
  target_include_directories(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${exe} PRIVATE ${F_UNDER_TEST} ${F_LIBS})
  irbl_warnings(${exe})
  list(JOIN F_COVERS " " covers)
  set_property(GLOBAL APPEND_STRING PROPERTY IRBL_FUZZ_MANIFEST "${what} ${covers}\n")
endfunction()

# Livox MID-360: point/IMU datagrams (parser, sequence check, frame assembler), control frames.
irbl_fuzz_target(livox_packet UNDER_TEST irbl_hal_livox
  COVERS hal/livox/packet_parser.cpp hal/livox/packet_encoder.cpp hal/livox/frame_assembler.cpp hal/livox/deskew.cpp)
irbl_fuzz_target(livox_control UNDER_TEST irbl_hal_livox COVERS hal/livox/control_frame.cpp hal/livox/crc.cpp)
# DroneCAN: frames into transfers, and each message decoder on a transfer payload.
irbl_fuzz_target(dronecan_reassembler UNDER_TEST irbl_hal_dronecan
  COVERS hal/dronecan/src/reassembler.cpp hal/dronecan/src/can_id.cpp)
irbl_fuzz_target(dronecan_raw_command UNDER_TEST irbl_hal_dronecan
  COVERS hal/dronecan/src/messages.cpp hal/dronecan/src/bit_stream.cpp)
irbl_fuzz_target(dronecan_esc_status UNDER_TEST irbl_hal_dronecan
  COVERS hal/dronecan/src/messages.cpp hal/dronecan/src/bit_stream.cpp hal/dronecan/src/float16.cpp)
irbl_fuzz_target(dronecan_node_status UNDER_TEST irbl_hal_dronecan
  COVERS hal/dronecan/src/messages.cpp hal/dronecan/src/bit_stream.cpp)
# External odometry: one datagram, and a stream of them through the stream checks.
irbl_fuzz_target(odometry_message UNDER_TEST irbl_hal_odometry_udp irbl_hal_odometry_auth
  COVERS hal/odometry_udp/src/odometry_message.cpp hal/odometry_udp/src/odometry_auth.cpp)
irbl_fuzz_target(odometry_stream UNDER_TEST irbl_hal_odometry_udp
  COVERS hal/odometry_udp/src/odometry_stream_check.cpp hal/odometry_udp/src/odometry_message.cpp)
# Files: the flight config (TOML), the simulator world (JSON), pcap captures, candump logs, flight logs.
irbl_fuzz_target(flight_config UNDER_TEST irbl_flight_config COVERS app/common/flight_config.cpp
                 app/common/flight_config_keys.cpp)
irbl_fuzz_target(sim_world UNDER_TEST irbl_sim_models COVERS app/models/src/world_json.cpp app/models/src/world_index.cpp app/models/src/obstacle.cpp)
irbl_fuzz_target(pcap_reader UNDER_TEST irbl_hal_replay_pcap COVERS hal/replay/pcap_file.cpp hal/replay/udp_frame.cpp)
irbl_fuzz_target(candump_log UNDER_TEST irbl_hal_replay_candump COVERS hal/replay/candump/candump_log.cpp)
irbl_fuzz_target(flight_log UNDER_TEST irbl_flight_log COVERS app/flight_log_reader.cpp)

get_property(manifest GLOBAL PROPERTY IRBL_FUZZ_MANIFEST)
file(WRITE ${CMAKE_BINARY_DIR}/fuzz-targets.txt "${manifest}")
