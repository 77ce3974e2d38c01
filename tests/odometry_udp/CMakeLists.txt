# External odometry over UDP: codec + stream checks (core, cross-run under qemu), the
# hal/linux UDP source on loopback, the fuzz entry point replayed over a seed corpus, and a
# libFuzzer build of it with clang (-DIRBL_BUILD_FUZZ=ON).
irbl_add_test(test_odometry_udp SOURCES odometry_message_test.cpp LIBS irbl_hal_odometry_udp LABEL core)
irbl_add_test(test_udp_odometry_source SOURCES udp_odometry_source_test.cpp LIBS irbl_hal_linux_odometry irbl_core LABEL unit)

file(GLOB IRBL_ODOMETRY_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/*.bin)
add_executable(odometry_fuzz_replay odometry_fuzz.cpp odometry_fuzz_replay.cpp)
target_link_libraries(odometry_fuzz_replay PRIVATE irbl_hal_odometry_udp)
irbl_warnings(odometry_fuzz_replay)
add_test(NAME odometry_fuzz_corpus COMMAND odometry_fuzz_replay ${IRBL_ODOMETRY_CORPUS})
set_tests_properties(odometry_fuzz_corpus PROPERTIES LABELS core)

option(IRBL_BUILD_FUZZ "Build libFuzzer targets (clang only)" OFF)
if(IRBL_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_executable(fuzz_odometry_udp odometry_fuzz.cpp)
  target_link_libraries(fuzz_odometry_udp PRIVATE irbl_hal_odometry_udp)
  target_compile_options(fuzz_odometry_udp PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_odometry_udp PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
