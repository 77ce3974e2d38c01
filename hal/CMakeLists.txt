# irbl_hal: the interfaces between the core and the machine (clock, sensors, ESC bus, log sink).
# Backends: hal/linux (sockets, SocketCAN, POSIX RT), hal/sim (simulated clock, lockstep executive), hal/replay
# (captures). The core never includes any of this.
add_library(irbl_hal INTERFACE)
target_include_directories(irbl_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
# Interfaces see core headers (capacities, fixed-size types) but link no core code.
target_include_directories(irbl_hal INTERFACE ${PROJECT_SOURCE_DIR}/core/include)
target_link_libraries(irbl_hal INTERFACE Eigen3::Eigen)

add_subdirectory(alloc_count)  # the replaced operator new that counts allocations (flight binary, tests)
add_subdirectory(dronecan)  # DroneCAN codec (pure), used by linux/replay
add_subdirectory(odometry_udp)  # external odometry codec (pure)
add_subdirectory(livox)  # Livox MID-360 protocol, pure
add_subdirectory(linux)
add_subdirectory(sim)
add_subdirectory(replay)
# Optional ROS 1 backend; configures to nothing when Debian's ROS packages are absent.
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(ros)
endif()
