# Timing-budget test of the flight binary (label timing: real time, tolerant bounds, release build).
if(TARGET irbl-flight)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME flight_sitl_timing_and_failsafe
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_flight.py $<TARGET_FILE:irbl-flight>
            ${CMAKE_BINARY_DIR}/flight_timing_report.json)
  set_tests_properties(flight_sitl_timing_and_failsafe PROPERTIES LABELS timing TIMEOUT 300 RUN_SERIAL TRUE)
endif()
# --hal linux refuses to start, naming the missing device (LiDAR, odometry, ESC bus).
if(TARGET irbl-flight AND TARGET irbl-odom-send)
  add_test(NAME flight_linux_refuses_start
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_linux_refusals.py $<TARGET_FILE:irbl-flight>
            $<TARGET_FILE:irbl-odom-send>)
  set_tests_properties(flight_linux_refuses_start PROPERTIES LABELS e2e TIMEOUT 150)
endif()
# The LiDAR link of --hal linux (config -> control client + receiver, bring-up, report) on loopback
# against the fake MID-360.
if(TARGET irbl_flight_lidar AND TARGET irbl_livox_fake_sensor)
  irbl_add_test(test_flight_lidar_link SOURCES lidar_link_test.cpp LIBS irbl_flight_lidar irbl_livox_fake_sensor irbl_hal_linux LABEL unit TIMING_SUITES)
  if(TARGET test_flight_lidar_link)
    target_compile_definitions(test_flight_lidar_link PRIVATE IRBL_HIL_CAPTURES="${PROJECT_SOURCE_DIR}/hil/captures")
  endif()
endif()
# The failsafe chain on the lockstep executive: exact mode sequences and times, hover and descent.
if(TARGET irbl_flight_stack)
  irbl_add_test(test_flight_failsafe_lockstep SOURCES failsafe_lockstep_test.cpp LIBS irbl_flight_stack LABEL unit)
  irbl_add_test(test_flight_fault_spec SOURCES fault_spec_test.cpp LIBS irbl_flight_stack LABEL unit)
endif()
# The fault matrix (docs/fault-matrix.md is this test's table, `make fault-matrix`): every fault
# meets its reaction on the lockstep clock.
if(TARGET irbl-flight)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME flight_fault_matrix
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fault_matrix.py $<TARGET_FILE:irbl-flight>
            ${CMAKE_BINARY_DIR}/fault-matrix.md --work ${CMAKE_BINARY_DIR}/fault_matrix)
  set_tests_properties(flight_fault_matrix PROPERTIES LABELS e2e TIMEOUT 900)
endif()
# The flight log survives kill -9 (label kill9: `ctest -L kill9`; 10 kills here, the campaign
# takes --kills N) and a full disk (label full_disk), both on SITL flights.
if(TARGET irbl-flight AND TARGET irbl-logconv)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME flight_log_survives_kill9
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_log_kill.py $<TARGET_FILE:irbl-flight>
            $<TARGET_FILE:irbl-logconv> ${CMAKE_BINARY_DIR}/flight_log_kill9 --kills 10)
  set_tests_properties(flight_log_survives_kill9 PROPERTIES LABELS "e2e;kill9" TIMEOUT 600 RUN_SERIAL TRUE)
  add_test(NAME flight_log_full_disk
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_log_full_disk.py $<TARGET_FILE:irbl-flight>
            $<TARGET_FILE:irbl-logconv> ${CMAKE_BINARY_DIR}/flight_log_full_disk)
  set_tests_properties(flight_log_full_disk PROPERTIES LABELS "e2e;full_disk" TIMEOUT 300)
endif()
