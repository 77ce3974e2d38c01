irbl_core_module(map SOURCES log_odds.cpp path_geometry.cpp waypoint.cpp traversability.cpp instantiations.cpp)
