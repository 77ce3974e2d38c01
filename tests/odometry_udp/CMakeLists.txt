# External odometry over UDP: codec + stream checks (core, cross-run under qemu) and the
# hal/linux UDP source on loopback. Their fuzz targets are in tests/fuzz.
irbl_add_test(test_odometry_udp SOURCES odometry_message_test.cpp LIBS irbl_hal_odometry_udp LABEL core)
irbl_add_test(test_udp_odometry_source SOURCES udp_odometry_source_test.cpp LIBS irbl_hal_linux_odometry irbl_core LABEL unit)
# Signed messages (libsodium: host builds only).
if(TARGET irbl_hal_odometry_auth)
  irbl_add_test(test_odometry_auth SOURCES odometry_auth_test.cpp LIBS irbl_hal_odometry_auth LABEL unit)
  irbl_add_test(test_udp_odometry_auth SOURCES udp_odometry_auth_test.cpp LIBS irbl_hal_linux_odometry LABEL unit)
endif()
