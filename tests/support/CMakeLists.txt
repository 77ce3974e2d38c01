irbl_add_test(test_support_containers
  SOURCES static_vector_test.cpp ring_buffer_test.cpp spsc_queue_test.cpp init_arena_test.cpp self_check_test.cpp
          perf_counter_test.cpp triple_buffer_test.cpp
  LIBS irbl_core_support Threads::Threads LABEL core)
irbl_add_test(test_alloc_guard SOURCES alloc_guard_test.cpp LIBS irbl_core_support LABEL core)
irbl_add_test(test_support_properties PROPERTY SOURCES container_properties_test.cpp LIBS irbl_core_support LABEL property)
irbl_add_test(test_support_crc32 SOURCES crc32_test.cpp LIBS irbl_core_support LABEL core)
