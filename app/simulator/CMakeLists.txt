# Run metrics (paper sec. V tables), metrics.json and trajectories.csv writers, paired differences.
# plot_top.py renders top.png from trajectories.csv + the world JSON.
add_library(irbl_sim_metrics STATIC metrics.cpp paired_difference.cpp)
target_include_directories(irbl_sim_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irbl_sim_metrics PUBLIC irbl_sim_models PRIVATE nlohmann_json::nlohmann_json)
irbl_warnings(irbl_sim_metrics)

# irbl-sim-world: generate/inspect scenario worlds (JSON) and a straight-line plot preview.
add_executable(irbl-sim-world world_tool_main.cpp)
target_link_libraries(irbl-sim-world PRIVATE irbl_sim_metrics irbl_sim_models)
irbl_warnings(irbl-sim-world)

# irbl-sim: the multi-robot simulator and the paper's experiments (runner, tables, plots, demo).
add_library(irbl_simulator STATIC multi_robot_sim.cpp paper_tables.cpp table_runner.cpp
                              scale_table.cpp trace_recorder.cpp ablation.cpp)
target_include_directories(irbl_simulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irbl_simulator PUBLIC irbl_core irbl_sim_models irbl_sim_metrics irbl_app_common Threads::Threads
                                     PRIVATE nlohmann_json::nlohmann_json)
irbl_warnings(irbl_simulator)

add_executable(irbl-sim sim_main.cpp)
target_link_libraries(irbl-sim PRIVATE irbl_simulator irbl_app_common)
target_compile_definitions(irbl-sim PRIVATE IRBL_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/app/simulator/plot_top.py")
irbl_warnings(irbl-sim)
install(TARGETS irbl-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
