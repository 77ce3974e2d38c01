irbl_core_module(geometry SOURCES seidel_lp.cpp mvie.cpp ciri_polytope.cpp obstacle_point_selection.cpp)
