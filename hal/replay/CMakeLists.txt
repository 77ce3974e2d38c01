add_library(irbl_hal_replay STATIC capture_clock.cpp)
target_include_directories(irbl_hal_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_replay PUBLIC irbl_hal)
irbl_warnings(irbl_hal_replay)
add_subdirectory(candump)  # issue 9: candump log reader/writer
