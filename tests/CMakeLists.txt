# Tests: GoogleTest via ctest. Native builds use Debian's GTest package; cross builds compile
# Debian's googletest sources with the cross compiler and run under qemu (CMAKE_CROSSCOMPILING_EMULATOR).
include(GoogleTest)
if(CMAKE_CROSSCOMPILING)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK ON CACHE BOOL "" FORCE)
  add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  if(NOT TARGET GTest::gtest)  # googletest >= 1.11 defines the namespaced aliases itself
    add_library(GTest::gtest ALIAS gtest)
    add_library(GTest::gtest_main ALIAS gtest_main)
  endif()
else()
  find_package(GTest REQUIRED CONFIG)
  # Property tests (RapidCheck) are host-only: Debian ships no cross build of it.
  find_package(rapidcheck CONFIG QUIET)
endif()

# Test support: the allocation guard (over irbl_alloc_count, the replaced global operator
# new/delete, linked into each test executable directly) + the Eigen no-malloc scope.
add_library(irbl_test_support INTERFACE)
target_include_directories(irbl_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/harness)
target_link_libraries(irbl_test_support INTERFACE GTest::gtest Eigen3::Eigen)

# irbl_add_test(<name> SOURCES ... [LIBS ...] [LABEL l] [PROPERTY] [ENV VAR=value ...]) : one gtest
# executable (ENV: the tests' environment, e.g. RC_PARAMS for a property's case count).
# Every test executable gets the allocation guard. One label per test (gtest_discover_tests splits
# lists): "core" = core unit tests, also run on the cross targets under qemu; "unit" = host-only
# unit tests; "property" (RapidCheck, host-only); "timing"; "e2e".
function(irbl_add_test name)
  cmake_parse_arguments(T "PROPERTY;TIMING_SUITES" "LABEL;LOCK" "SOURCES;LIBS;ENV" ${ARGN})
  if(T_PROPERTY AND NOT TARGET rapidcheck_gtest)
    return()
  endif()
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  # Cross builds run only the core unit tests (under qemu): do not build the others there.
  if(CMAKE_CROSSCOMPILING AND NOT T_LABEL STREQUAL "core")
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE irbl_alloc_count irbl_test_support GTest::gtest_main ${T_LIBS})
  if(T_PROPERTY)
    target_link_libraries(${name} PRIVATE rapidcheck rapidcheck_gtest)
  endif()
  irbl_warnings(${name})
  set(props LABELS ${T_LABEL})
  set(timing_props LABELS timing)
  if(T_ENV)
    list(APPEND props ENVIRONMENT "${T_ENV}")
    list(APPEND timing_props ENVIRONMENT "${T_ENV}")
  endif()
  if(T_LOCK)  # the binary's tests share a resource (fixed ports): ctest runs them one at a time
    list(APPEND props RESOURCE_LOCK ${T_LOCK})
    list(APPEND timing_props RESOURCE_LOCK ${T_LOCK})
  endif()
  if(T_TIMING_SUITES)
    # Its suites named *Timing hold wall-clock bounds on a real clock: they run under the timing
    # label (release build only), the rest of the binary under its own label.
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 TEST_FILTER "-*Timing.*"
                         PROPERTIES ${props})
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 TEST_FILTER "*Timing.*"
                         PROPERTIES ${timing_props})
  else()
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 120 PROPERTIES ${props})
  endif()
endfunction()

add_subdirectory(support)
foreach(module geometry cell map control estimation pipeline hal app sim sim_e2e flight)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(livox)  # Livox MID-360 HAL tests

# --- CAN ESC bus: DroneCAN codec, SocketCAN bus, candump logs ---
add_subdirectory(can)
# --- end CAN ESC bus
add_subdirectory(deploy)  # preflight, systemd notify, packages
add_subdirectory(odometry_udp)  # external odometry input
add_subdirectory(fuzz)  # every decoder of outside bytes: libFuzzer targets, corpus replays
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(docs)  # README.md's commands, run from the build
endif()
# ROS 1 bridge / rosbag tests (LABEL ros): only when hal/ros found Debian's ROS packages.
if(TARGET irbl_hal_ros)
  add_subdirectory(ros)
endif()

if(IRBL_BUILD_BENCH AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(bench)
endif()

# Out-of-tree consumer: cmake --install this build into a scratch prefix, then configure, build
# and run a tiny project that does find_package(irbl) and links irbl::core.
# Not under sanitizers: the installed archive would need the consumer to link the ASan runtime.
if(NOT CMAKE_CROSSCOMPILING AND NOT IRBL_SANITIZE)
  add_test(NAME install_consumer
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
            -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/install_consumer
            -DWORK_DIR=${CMAKE_BINARY_DIR}/install_consumer_test
            -DGENERATOR=${CMAKE_GENERATOR} -DCXX=${CMAKE_CXX_COMPILER}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run_consumer.cmake)
  set_tests_properties(install_consumer PROPERTIES LABELS "install" TIMEOUT 300)
endif()

# Files hold no work history (git does): the same check as `make lint`, run with the dev suite.
if(NOT CMAKE_CROSSCOMPILING AND IRBL_SANITIZE)
  add_test(NAME history_words COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-history-words.sh)
  set_tests_properties(history_words PROPERTIES LABELS "lint" TIMEOUT 60)
endif()
