# External odometry over UDP: the message codec and the stream checks. Pure code on
# byte spans (no OS headers, no allocation), so its tests are "core" and run on the ARM targets.
add_library(irbl_hal_odometry_udp STATIC src/odometry_message.cpp src/odometry_stream_check.cpp
                                         src/odometry_auth_verdict.cpp)
target_include_directories(irbl_hal_odometry_udp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(irbl_hal_odometry_udp PUBLIC cxx_std_20)
target_link_libraries(irbl_hal_odometry_udp PUBLIC irbl_hal)  # sensor_clock.hpp (header only)
irbl_warnings(irbl_hal_odometry_udp)
irbl_rt_code(irbl_hal_odometry_udp)

# Signed messages: HMAC-SHA256 from libsodium (not in the cross sysroots: host builds only).
if(IRBL_WITH_SODIUM)
  add_library(irbl_hal_odometry_auth STATIC src/odometry_auth.cpp)
  target_link_libraries(irbl_hal_odometry_auth PUBLIC irbl_hal_odometry_udp PRIVATE PkgConfig::SODIUM)
  irbl_warnings(irbl_hal_odometry_auth)
  irbl_rt_code(irbl_hal_odometry_auth)
endif()
