# irbl_hal_livox: Livox MID-360 (SDK2) protocol, pure: packet parser/encoder, CRCs, control frame,
# frame assembler and de-skew hook. No sockets or files (those are in hal/linux and hal/replay),
# so it is built and tested on the cross targets too. Its fuzz targets are in tests/fuzz.
add_library(irbl_hal_livox STATIC crc.cpp packet_parser.cpp packet_encoder.cpp frame_assembler.cpp deskew.cpp
                                  control_frame.cpp)
target_include_directories(irbl_hal_livox PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_livox PUBLIC irbl_hal)
irbl_warnings(irbl_hal_livox)
irbl_rt_code(irbl_hal_livox)
