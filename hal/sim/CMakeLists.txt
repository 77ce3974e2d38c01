add_library(irbl_hal_sim STATIC sim_clock.cpp)
target_include_directories(irbl_hal_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_sim PUBLIC irbl_hal)
irbl_warnings(irbl_hal_sim)
