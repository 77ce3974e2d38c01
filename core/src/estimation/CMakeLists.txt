irbl_core_module(estimation SOURCES mahony_filter.cpp marker_detector.cpp neighbour_tracker.cpp)
