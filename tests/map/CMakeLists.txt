# Map module tests. Small grids via template parameters keep every binary fast under qemu.
set(IRBL_MAP_TEST_LIBS irbl_core_map irbl_core_support)
irbl_add_test(test_map_dda SOURCES dda_test.cpp LIBS ${IRBL_MAP_TEST_LIBS} LABEL core)
irbl_add_test(test_map_local SOURCES local_map_test.cpp LIBS ${IRBL_MAP_TEST_LIBS} LABEL core)
irbl_add_test(test_map_global SOURCES global_map_test.cpp LIBS ${IRBL_MAP_TEST_LIBS} LABEL core)
irbl_add_test(test_map_planner SOURCES planner_test.cpp LIBS ${IRBL_MAP_TEST_LIBS} LABEL core)
irbl_add_test(test_map_waypoint SOURCES waypoint_test.cpp LIBS ${IRBL_MAP_TEST_LIBS} LABEL core)
irbl_add_test(test_map_traversability SOURCES traversability_test.cpp LIBS ${IRBL_MAP_TEST_LIBS} LABEL core)
irbl_add_test(test_map_alloc SOURCES alloc_test.cpp LIBS ${IRBL_MAP_TEST_LIBS} LABEL core)
