# Build identity baked into every binary (--version and the head of every log/report).
find_package(Git QUIET)
set(IRBL_GIT_REVISION "unknown")
if(GIT_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/.git)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE IRBL_GIT_REVISION
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT IRBL_GIT_REVISION)
    set(IRBL_GIT_REVISION "unknown")
  endif()
endif()
set(IRBL_TARGET_ARCH ${CMAKE_SYSTEM_PROCESSOR})
if(NOT IRBL_TARGET_ARCH)
  set(IRBL_TARGET_ARCH ${CMAKE_HOST_SYSTEM_PROCESSOR})
endif()
