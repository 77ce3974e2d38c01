# External odometry over UDP: codec + stream checks (core, cross-run under qemu) and the
# hal/linux UDP source on loopback. Their fuzz targets are in tests/fuzz.
irbl_add_test(test_odometry_udp SOURCES odometry_message_test.cpp LIBS irbl_hal_odometry_udp LABEL core)
irbl_add_test(test_udp_odometry_source SOURCES udp_odometry_source_test.cpp LIBS irbl_hal_linux_odometry irbl_core LABEL unit)
# Signed messages (libsodium: host builds only).
if(TARGET irbl_hal_odometry_auth)
  irbl_add_test(test_odometry_auth SOURCES odometry_auth_test.cpp LIBS irbl_hal_odometry_auth LABEL unit)
  irbl_add_test(test_udp_odometry_auth SOURCES udp_odometry_auth_test.cpp LIBS irbl_hal_linux_odometry LABEL unit)
endif()
# irbl-odom-send --key, read by an independent verifier (Python hmac/hashlib, struct, zlib).
if(TARGET irbl_hal_odometry_auth AND TARGET irbl-odom-send AND NOT CMAKE_CROSSCOMPILING)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME odometry_signed_sender_python_check
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_signed_sender.py $<TARGET_FILE:irbl-odom-send>)
  set_tests_properties(odometry_signed_sender_python_check PROPERTIES LABELS unit TIMEOUT 60)
endif()
