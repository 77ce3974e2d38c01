# Livox MID-360 protocol tests (issue #8). The pure ones are LABEL core: cross-built, run under qemu.
irbl_add_test(test_livox_crc SOURCES crc_test.cpp LIBS irbl_hal_livox LABEL core)
irbl_add_test(test_livox_parser SOURCES parser_test.cpp LIBS irbl_hal_livox LABEL core)
irbl_add_test(test_livox_assembler SOURCES frame_assembler_test.cpp LIBS irbl_hal_livox LABEL core)
irbl_add_test(test_livox_control_frame SOURCES control_frame_test.cpp LIBS irbl_hal_livox LABEL core)
irbl_add_test(test_livox_roundtrip SOURCES roundtrip_property_test.cpp LIBS irbl_hal_livox LABEL property PROPERTY)
irbl_add_test(test_livox_fuzz_corpus SOURCES fuzz_corpus_test.cpp LIBS irbl_hal_livox LABEL core)
if(TARGET test_livox_fuzz_corpus)
  target_compile_definitions(test_livox_fuzz_corpus PRIVATE
    IRBL_LIVOX_CORPUS_DIR="${PROJECT_SOURCE_DIR}/hal/livox/fuzz/corpus")
endif()
