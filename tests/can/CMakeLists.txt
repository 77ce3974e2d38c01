# CAN ESC bus tests. Codec tests are LABEL core (also run cross-built under qemu-user).
irbl_add_test(test_dronecan_vectors SOURCES dronecan_vectors_test.cpp LIBS irbl_hal_dronecan LABEL core)
irbl_add_test(test_dronecan_float16 SOURCES float16_test.cpp LIBS irbl_hal_dronecan LABEL core)
irbl_add_test(test_dronecan_reassembler SOURCES reassembler_test.cpp LIBS irbl_hal_dronecan LABEL core)
irbl_add_test(test_dronecan_properties PROPERTY SOURCES dronecan_properties_test.cpp LIBS irbl_hal_dronecan LABEL property)

# Reassembler fuzzing: the seed corpus replays through the same entry point in every native build;
# with Clang and -DIRBL_BUILD_FUZZ=ON a libFuzzer binary is built as well:
#   build/clang/bin/fuzz_dronecan_reassembler -max_total_time=60 tests/can/corpus/reassembler
if(NOT CMAKE_CROSSCOMPILING)
  add_executable(fuzz_dronecan_reassembler_replay fuzz_reassembler.cpp fuzz_replay_main.cpp)
  target_link_libraries(fuzz_dronecan_reassembler_replay PRIVATE irbl_hal_dronecan)
  irbl_warnings(fuzz_dronecan_reassembler_replay)
  add_test(NAME fuzz_dronecan_reassembler_corpus
           COMMAND fuzz_dronecan_reassembler_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/reassembler)
  set_tests_properties(fuzz_dronecan_reassembler_corpus PROPERTIES LABELS unit)
endif()
option(IRBL_BUILD_FUZZ "Build libFuzzer targets (Clang only)" OFF)
if(IRBL_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  file(GLOB _dronecan_src ${PROJECT_SOURCE_DIR}/hal/dronecan/src/*.cpp)
  add_executable(fuzz_dronecan_reassembler fuzz_reassembler.cpp ${_dronecan_src})
  target_include_directories(fuzz_dronecan_reassembler PRIVATE ${PROJECT_SOURCE_DIR}/hal/dronecan/include
                                                               ${PROJECT_SOURCE_DIR}/hal/include)
  target_compile_options(fuzz_dronecan_reassembler PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_dronecan_reassembler PRIVATE -fsanitize=fuzzer,address,undefined)
  irbl_warnings(fuzz_dronecan_reassembler)
endif()

# DroneCAN ESC bus logic on the in-process loopback fake (the host kernel has no CAN).
if(TARGET irbl_hal_linux_can AND TARGET irbl_core)
  irbl_add_test(test_dronecan_esc_bus SOURCES dronecan_esc_bus_test.cpp LIBS irbl_hal_linux_can irbl_core LABEL unit)
endif()

# candump log format (pure) and python3-can as an independent reader of our logs.
irbl_add_test(test_candump_log SOURCES candump_log_test.cpp LIBS irbl_hal_replay_candump LABEL core)
if(TARGET irbl-candump-tool AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME candump_python_can
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python_can_check.sh $<TARGET_FILE:irbl-candump-tool>
                   ${CMAKE_CURRENT_BINARY_DIR}/python_can_check)
  set_tests_properties(candump_python_can PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
endif()

# Real-kernel SocketCAN tests: LABEL socketcan; they pass in the VM rig (hil/vm/socketcan-tests.sh)
# and skip loudly where the kernel has no CAN.
if(TARGET irbl_hal_linux_can AND NOT CMAKE_CROSSCOMPILING)
  irbl_add_test(test_socketcan_transport SOURCES socketcan_transport_test.cpp LIBS irbl_hal_linux_can LABEL socketcan)
endif()
