# irbl_hal_linux_can: DroneCAN ESC bus over a CanTransport, and the SocketCAN CAN_RAW
# transport. The bus logic has no OS headers (tested with an in-process fake); the socket lives
# in socketcan_transport.cpp.
add_library(irbl_hal_linux_can STATIC dronecan_esc_bus.cpp socketcan_transport.cpp)
target_include_directories(irbl_hal_linux_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_linux_can PUBLIC irbl_hal irbl_hal_dronecan irbl_core_support)
irbl_warnings(irbl_hal_linux_can)
irbl_rt_code(irbl_hal_linux_can)
