# The simulation backend of the HAL: simulated time and the lockstep executive that runs the rate
# groups on it (the world and physics models it drives are in app/models).
add_library(irbl_hal_sim STATIC sim_clock.cpp lockstep_executive.cpp)
target_include_directories(irbl_hal_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_sim PUBLIC irbl_hal)
irbl_warnings(irbl_hal_sim)
