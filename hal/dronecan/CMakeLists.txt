# irbl_hal_dronecan: DroneCAN (UAVCAN v0) codec, pure and allocation-free (no OS headers): CAN ID
# layout, tail byte, multi-frame transfers with CRC, RawCommand / Status / NodeStatus payloads, and
# a fixed-slot reassembler. Used by hal/linux (SocketCAN ESC bus), hal/replay and irbl-esc-sim;
# built for the cross targets too (its tests are LABEL core).
add_library(irbl_hal_dronecan STATIC
  src/bit_stream.cpp src/float16.cpp src/can_id.cpp src/messages.cpp src/transfer_encoder.cpp src/reassembler.cpp)
target_include_directories(irbl_hal_dronecan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_dronecan PUBLIC irbl_hal)
irbl_core_warnings(irbl_hal_dronecan)
irbl_rt_code(irbl_hal_dronecan)
