add_library(irbl_hal_linux STATIC monotonic_clock.cpp rt_executive.cpp file_log_writer.cpp)
target_include_directories(irbl_hal_linux PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_linux PUBLIC irbl_hal Threads::Threads)
irbl_warnings(irbl_hal_linux)
irbl_rt_code(irbl_hal_linux)
add_subdirectory(can)  # DroneCAN ESC bus + SocketCAN transport

# ---- external odometry over UDP (codec in hal/odometry_udp) ---------------------------------------
# With libsodium the receiver checks signed messages; without it (cross builds) it refuses a key.
add_library(irbl_hal_linux_odometry STATIC udp_odometry_source.cpp key_file.cpp)
target_include_directories(irbl_hal_linux_odometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_linux_odometry PUBLIC irbl_hal irbl_hal_odometry_udp)
if(TARGET irbl_hal_odometry_auth)
  target_link_libraries(irbl_hal_linux_odometry PUBLIC irbl_hal_odometry_auth)
  target_compile_definitions(irbl_hal_linux_odometry PRIVATE IRBL_HAVE_ODOMETRY_AUTH=1)
endif()
irbl_warnings(irbl_hal_linux_odometry)
irbl_rt_code(irbl_hal_linux_odometry)

# ---- Livox MID-360 live receiver + control client -----------------------------------------------
if(TARGET irbl_hal_livox)
  add_library(irbl_hal_linux_livox STATIC livox_receiver.cpp livox_control_client.cpp)
  target_include_directories(irbl_hal_linux_livox PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(irbl_hal_linux_livox PUBLIC irbl_hal_livox Threads::Threads)
  irbl_warnings(irbl_hal_linux_livox)
  irbl_rt_code(irbl_hal_linux_livox)
endif()
