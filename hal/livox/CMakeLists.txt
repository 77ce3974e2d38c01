# irbl_hal_livox: Livox MID-360 (SDK2) protocol, pure: packet parser/encoder, CRCs, control frame,
# frame assembler and de-skew hook. No sockets or files (those are in hal/linux and hal/replay),
# so it is built and tested on the cross targets too.
add_library(irbl_hal_livox STATIC crc.cpp packet_parser.cpp packet_encoder.cpp frame_assembler.cpp deskew.cpp
                                  control_frame.cpp fuzz_entry.cpp)
target_include_directories(irbl_hal_livox PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_livox PUBLIC irbl_hal)
irbl_warnings(irbl_hal_livox)

option(IRBL_BUILD_FUZZERS "Build libFuzzer targets (clang only; make fuzz / fuzz-smoke)" OFF)
# libFuzzer target (clang only): cmake --build build/fuzz --target fuzz_livox_parser
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND IRBL_BUILD_FUZZERS)
  # Coverage feedback needs the library itself instrumented, not only the entry file. Undefined
  # behaviour aborts (-fno-sanitize-recover): a report alone would let the smoke run pass.
  target_compile_options(irbl_hal_livox PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
  add_executable(fuzz_livox_parser fuzz/fuzz_livox_parser.cpp)
  target_compile_options(fuzz_livox_parser PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(fuzz_livox_parser PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_livox_parser PRIVATE irbl_hal_livox)
  irbl_warnings(fuzz_livox_parser)
endif()
