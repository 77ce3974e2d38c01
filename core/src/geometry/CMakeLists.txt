irbl_core_module(geometry SOURCES seidel_lp.cpp mvie.cpp ciri_polytope.cpp obstacle_point_selection.cpp)
# CIRI's per-point passes: sqrt inlines and the loops vectorise only without errno (nothing in core
# reads it) and without trapping-math (core never enables FP traps; a select of a division result
# counts as control flow otherwise).
set_source_files_properties(ciri_polytope.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
