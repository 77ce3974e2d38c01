# irbl_hal_replay_candump: can-utils log lines (candump -l / canplayer), pure text codec.
add_library(irbl_hal_replay_candump STATIC candump_log.cpp)
target_include_directories(irbl_hal_replay_candump PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_replay_candump PUBLIC irbl_hal)
irbl_core_warnings(irbl_hal_replay_candump)
