# CAN ESC HIL tools: simulated ESC node, flight-side load test, candump log tool.
add_executable(irbl-esc-sim esc_sim_main.cpp)
# The motor model is the SITL's too (app/models).
target_link_libraries(irbl-esc-sim PRIVATE irbl_hal_linux_can irbl_hal_dronecan irbl_sim_models CLI11::CLI11)
irbl_warnings(irbl-esc-sim)

add_executable(irbl-can-loadtest can_loadtest_main.cpp)
target_link_libraries(irbl-can-loadtest PRIVATE irbl_hal_linux_can CLI11::CLI11 Threads::Threads)
irbl_warnings(irbl-can-loadtest)

add_executable(irbl-candump-tool candump_tool_main.cpp)
target_link_libraries(irbl-candump-tool PRIVATE irbl_hal_replay_candump irbl_hal_dronecan CLI11::CLI11)
irbl_warnings(irbl-candump-tool)

install(TARGETS irbl-esc-sim irbl-can-loadtest irbl-candump-tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
