# End-to-end simulator runs (release build; label e2e): short scenarios that must reach their goals
# safely, and reproduce byte for byte from the same seed.
if(TARGET irbl-sim)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME sim_e2e_head_on_swap
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_run.py $<TARGET_FILE:irbl-sim>
            ${CMAKE_BINARY_DIR}/e2e/head_on 0.2 --scenario crossing --robots 2 --seed 3 --max-time 60 --twin)
  add_test(NAME sim_e2e_crossing_4
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_run.py $<TARGET_FILE:irbl-sim>
            ${CMAKE_BINARY_DIR}/e2e/crossing4 0.2 --scenario crossing --robots 4 --seed 5 --max-time 80)
  add_test(NAME sim_e2e_world_cache
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_world_cache.py $<TARGET_FILE:irbl-sim>
            ${CMAKE_BINARY_DIR}/e2e/world_cache)
  add_test(NAME sim_e2e_trace
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_trace.py $<TARGET_FILE:irbl-sim>
            ${CMAKE_BINARY_DIR}/e2e/trace)
  add_test(NAME sim_e2e_swap_forest_6
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_run.py $<TARGET_FILE:irbl-sim>
            ${CMAKE_BINARY_DIR}/e2e/swap_forest6 0.2 --scenario swap-forest --robots 6 --seed 2 --max-time 90 --twin)
  add_test(NAME sim_e2e_scale_table
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_scale_table.py $<TARGET_FILE:irbl-sim>
            ${CMAKE_BINARY_DIR}/e2e/scale_table)
  set_tests_properties(sim_e2e_head_on_swap sim_e2e_crossing_4 sim_e2e_world_cache sim_e2e_trace sim_e2e_swap_forest_6
                       sim_e2e_scale_table PROPERTIES LABELS e2e TIMEOUT 900)
endif()
