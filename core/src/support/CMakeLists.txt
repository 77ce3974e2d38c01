irbl_core_module(support SOURCES self_check.cpp)
