# Deployment: preflight checks with fake sysfs trees and network namespaces, systemd
# notify with a fake socket, and the flight binary's notify/watchdog path end to end.
if(TARGET irbl_flight_deploy)
  irbl_add_test(test_deploy_preflight SOURCES preflight_test.cpp LIBS irbl_flight_deploy LABEL unit)
  if(TARGET test_deploy_preflight)
    target_compile_definitions(test_deploy_preflight PRIVATE IRBL_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
    # The fake MID-360 answers the LiDAR discovery row on loopback.
    if(TARGET irbl_livox_fake_sensor)
      target_link_libraries(test_deploy_preflight PRIVATE irbl_livox_fake_sensor)
      target_compile_definitions(test_deploy_preflight PRIVATE IRBL_HAVE_FAKE_SENSOR=1)
    endif()
  endif()
  irbl_add_test(test_deploy_sd_notify SOURCES sd_notify_test.cpp LIBS irbl_flight_deploy LABEL unit)
endif()
if(TARGET irbl-flight AND NOT CMAKE_CROSSCOMPILING)
  # A fake Livox sensor in a second network namespace behind a veth pair (needs root and ip netns;
  # skipped otherwise).
  add_test(NAME deploy_preflight_netns
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/preflight_netns_test.sh $<TARGET_FILE:irbl-flight> ${CMAKE_CURRENT_SOURCE_DIR}/fake_livox.py)
  set_tests_properties(deploy_preflight_netns PROPERTIES LABELS unit TIMEOUT 120 SKIP_RETURN_CODE 77 RUN_SERIAL ON)
  # sched_fifo / mlockall rows with and without the rights (prlimit + a user namespace).
  add_test(NAME deploy_preflight_rt_limits COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/preflight_rt_limits_test.sh $<TARGET_FILE:irbl-flight>)
  set_tests_properties(deploy_preflight_rt_limits PROPERTIES LABELS unit TIMEOUT 60 SKIP_RETURN_CODE 77)
  # irbl-flight --hal sim under a fake systemd: READY=1, WATCHDOG=1 while nominal, none after the
  # LiDAR-silence failsafe.
  add_test(NAME deploy_flight_sd_notify
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fake_systemd.py $<TARGET_FILE:irbl-flight>)
  set_tests_properties(deploy_flight_sd_notify PROPERTIES LABELS e2e TIMEOUT 120)
endif()
