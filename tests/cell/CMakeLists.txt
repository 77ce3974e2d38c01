# Cell module tests. Each asserts against an independent oracle.
set(IRBL_CELL_TEST_LIBS irbl_core_cell irbl_core_geometry irbl_core_support)

# CWVD, FoV presets, sampling of B, projection (brute force over the raw inputs).
irbl_add_test(test_cell_geometry
  SOURCES cwvd_test.cpp fov_test.cpp samples_test.cpp projection_test.cpp
  LIBS ${IRBL_CELL_TEST_LIBS} LABEL core)
# Centroids (fine-grid sums), rules (closed forms, brute-force beta_min scan), parameters.
irbl_add_test(test_cell_centroids_rules
  SOURCES centroid_test.cpp rules_test.cpp
  LIBS ${IRBL_CELL_TEST_LIBS} LABEL core)
# Cell::step end to end (CIRI and the fallback C), failures and their hold/escape, RBL-2D.
irbl_add_test(test_cell_step SOURCES cell_test.cpp obstacle_escape_test.cpp LIBS ${IRBL_CELL_TEST_LIBS} LABEL core)
# Safe-overflow rules: a capacity over its limit upstream or in the cell leaves B clear of all of
# the input (brute force over everything left out).
irbl_add_test(test_cell_overflow SOURCES cell_overflow_test.cpp LIBS ${IRBL_CELL_TEST_LIBS} LABEL core)
# 10,000 steps under the allocation guard and Eigen's no-malloc switch.
irbl_add_test(test_cell_alloc SOURCES cell_alloc_test.cpp LIBS ${IRBL_CELL_TEST_LIBS} LABEL core)
if(TARGET test_cell_alloc AND (IRBL_SANITIZE OR CMAKE_BUILD_TYPE STREQUAL "Debug" OR CMAKE_CROSSCOMPILING))
  # Debug/ASan/qemu: unoptimised Eigen makes a step ~1.5 ms even at h = 1 m, so these builds run
  # 300 CIRI + 2,500 separating-plane + 250 RBL-2D steps under the guard (the full 10,000 + 10,000
  # + 1,000 run in Release host builds).
  target_compile_definitions(test_cell_alloc PRIVATE IRBL_CELL_ALLOC_CIRI_STEPS=300 IRBL_CELL_ALLOC_STEPS=2500
                                                     IRBL_CELL_ALLOC_SPACING=1.0)
endif()
# Multi-robot toy loop (seeded property loops, host-only: ~3k cell steps).
irbl_add_test(test_cell_swarm SOURCES cell_swarm_test.cpp LIBS ${IRBL_CELL_TEST_LIBS} LABEL unit)
