# Build identity baked into every binary (--version and the head of every log/report). The git
# revision is written at build time by cmake/IrblGitRevision.cmake (app/CMakeLists.txt).
set(IRBL_TARGET_ARCH ${CMAKE_SYSTEM_PROCESSOR})
if(NOT IRBL_TARGET_ARCH)
  set(IRBL_TARGET_ARCH ${CMAKE_HOST_SYSTEM_PROCESSOR})
endif()
