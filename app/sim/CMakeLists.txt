# Simulator pieces under app/sim. irbl_sim_metrics: run metrics (paper sec. V tables), metrics.json
# and trajectories.csv writers. plot_top.py renders top.png from trajectories.csv + the world JSON.
find_package(nlohmann_json 3 REQUIRED)
add_library(irbl_sim_metrics STATIC metrics.cpp paired_difference.cpp)
target_include_directories(irbl_sim_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irbl_sim_metrics PUBLIC irbl_hal_sim PRIVATE nlohmann_json::nlohmann_json)
irbl_warnings(irbl_sim_metrics)

# irbl-sim-world: generate/inspect scenario worlds (JSON) and a straight-line plot preview.
add_executable(irbl-sim-world world_tool_main.cpp)
target_link_libraries(irbl-sim-world PRIVATE irbl_sim_metrics irbl_hal_sim)
irbl_warnings(irbl-sim-world)
