irbl_add_test(test_geometry_lp SOURCES seidel_lp_test.cpp LIBS irbl_core_geometry LABEL core)
irbl_add_test(test_geometry_mvie SOURCES mvie_test.cpp LIBS irbl_core_geometry LABEL core)
if(TARGET irbl_reference_geometry)
  irbl_add_test(test_geometry_mvie_nlopt SOURCES mvie_nlopt_test.cpp LIBS irbl_core_geometry irbl_reference_geometry LABEL unit)
endif()
irbl_add_test(test_geometry_ciri SOURCES ciri_test.cpp LIBS irbl_core_geometry LABEL core)
irbl_add_test(test_geometry_point_selection SOURCES obstacle_point_selection_test.cpp LIBS irbl_core_geometry LABEL core)
irbl_add_test(test_geometry_ciri_alloc SOURCES ciri_alloc_test.cpp LIBS irbl_core_geometry LABEL unit)
irbl_add_test(test_geometry_properties PROPERTY SOURCES ciri_properties_test.cpp LIBS irbl_core_geometry LABEL property)
# The 200 shared scenes against brute force and SUPER's csv (host-only: 9.8 MB of points).
irbl_add_test(test_geometry_ciri_scenes SOURCES ciri_scenes_test.cpp LIBS irbl_core_geometry LABEL unit)
target_compile_definitions(test_geometry_ciri_scenes PRIVATE
                           IRBL_CIRI_SCENES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/ciri_scenes")
