# irbl_alloc_count: the one replacement of the global operator new, counting allocations per thread
# and on marked RT threads (irbl-flight's "allocations after init", the tests' AllocGuard). OBJECT
# library so the replacement is always linked in: link it directly into each executable (object
# files do not travel through other targets). It keeps exceptions: operator new throws bad_alloc.
add_library(irbl_alloc_count OBJECT alloc_count.cpp)
target_include_directories(irbl_alloc_count PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
irbl_core_warnings(irbl_alloc_count)
