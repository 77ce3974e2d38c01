# Simulator world, sensors and metrics (host-only unit tests).
find_package(nlohmann_json 3 REQUIRED)
irbl_add_test(test_sim_world SOURCES world_test.cpp generator_test.cpp scale_scenario_test.cpp ray_fan_test.cpp
  LIBS irbl_sim_models LABEL unit)
irbl_add_test(test_sim_sensors SOURCES lidar_test.cpp odometry_test.cpp neighbour_sensing_test.cpp
  LIBS irbl_sim_models irbl_core_estimation irbl_core_support LABEL unit)
if(TARGET irbl_sim_metrics)
  irbl_add_test(test_sim_metrics SOURCES metrics_test.cpp paired_difference_test.cpp LIBS irbl_sim_metrics nlohmann_json::nlohmann_json LABEL unit)
endif()
if(TARGET irbl_simulator)
  irbl_add_test(test_sim_table_runner SOURCES table_runner_test.cpp scale_table_test.cpp LIBS irbl_simulator LABEL unit)
endif()

# The plot script renders a generated world with preview trajectories into a non-empty PNG.
# Debian's python3 (with python3-matplotlib), not a pyenv/venv one that may lack matplotlib.
find_program(IRBL_PLOT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(IRBL_PLOT_PYTHON)
  execute_process(COMMAND ${IRBL_PLOT_PYTHON} -c "import matplotlib" RESULT_VARIABLE plot_python_rc OUTPUT_QUIET ERROR_QUIET)
endif()
if(TARGET irbl-sim-world AND IRBL_PLOT_PYTHON AND plot_python_rc EQUAL 0)
  set(plot_dir ${CMAKE_CURRENT_BINARY_DIR}/plot_top)
  add_test(NAME sim_plot_top
    COMMAND sh -c "mkdir -p ${plot_dir} && $<TARGET_FILE:irbl-sim-world> --scenario forest --robots 5 --seed 1 --density 16 --out ${plot_dir}/world.json --preview-csv ${plot_dir}/trajectories.csv && ${IRBL_PLOT_PYTHON} ${PROJECT_SOURCE_DIR}/app/simulator/plot_top.py --csv ${plot_dir}/trajectories.csv --world ${plot_dir}/world.json --out ${plot_dir}/top.png && test -s ${plot_dir}/top.png")
  set_tests_properties(sim_plot_top PROPERTIES LABELS unit TIMEOUT 120)
endif()

# Cross-check with the map module's tau (eq. 8) when that module is built.
if(TARGET irbl_core_map)
  irbl_add_test(test_sim_tau_compare SOURCES tau_compare_test.cpp LIBS irbl_sim_models irbl_core_map irbl_core_support LABEL unit)
endif()
