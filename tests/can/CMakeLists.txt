# CAN ESC bus tests. Codec tests are LABEL core (also run cross-built under qemu-user).
irbl_add_test(test_dronecan_vectors SOURCES dronecan_vectors_test.cpp LIBS irbl_hal_dronecan LABEL core)
irbl_add_test(test_dronecan_float16 SOURCES float16_test.cpp LIBS irbl_hal_dronecan LABEL core)
irbl_add_test(test_dronecan_reassembler SOURCES reassembler_test.cpp LIBS irbl_hal_dronecan LABEL core)
irbl_add_test(test_dronecan_properties PROPERTY SOURCES dronecan_properties_test.cpp LIBS irbl_hal_dronecan LABEL property)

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
