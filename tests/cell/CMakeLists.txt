# Cell module tests (issue 3, items 2 and 4-8). Each asserts against an independent oracle.
set(IRBL_CELL_TEST_LIBS irbl_core_cell irbl_core_geometry irbl_core_support)

# CWVD, FoV presets, sampling of B, projection (brute force over the raw inputs).
irbl_add_test(test_cell_geometry
  SOURCES cwvd_test.cpp fov_test.cpp samples_test.cpp projection_test.cpp
  LIBS ${IRBL_CELL_TEST_LIBS} LABEL core)
# Centroids (fine-grid sums), rules (closed forms, brute-force beta_min scan), parameters.
irbl_add_test(test_cell_centroids_rules
  SOURCES centroid_test.cpp rules_test.cpp
  LIBS ${IRBL_CELL_TEST_LIBS} LABEL core)
# Cell::step end to end (CIRI and the fallback C), failures, RBL-2D.
irbl_add_test(test_cell_step SOURCES cell_test.cpp LIBS ${IRBL_CELL_TEST_LIBS} LABEL core)
