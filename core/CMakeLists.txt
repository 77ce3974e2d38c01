# irbl_core: pure computation (no OS headers, no threads, no I/O, no heap after init). Eigen only.
#
# Each module (core/src/<module>/) is an OBJECT library irbl_core_<module> so a module's tests can
# be built alone; irbl_core is the one static library made of all of them (exported as irbl::core).
set(IRBL_CORE_MODULES "" CACHE INTERNAL "")

function(irbl_core_module name)
  cmake_parse_arguments(M "" "" "SOURCES" ${ARGN})
  add_library(irbl_core_${name} OBJECT ${M_SOURCES})
  target_include_directories(irbl_core_${name} PUBLIC ${PROJECT_SOURCE_DIR}/core/include)
  target_link_libraries(irbl_core_${name} PUBLIC Eigen3::Eigen)
  irbl_core_warnings(irbl_core_${name})
  irbl_rt_code(irbl_core_${name})
  set(IRBL_CORE_MODULES ${IRBL_CORE_MODULES} ${name} CACHE INTERNAL "")
endfunction()

# Modules, in dependency order. A module folder is added when it has a CMakeLists.txt.
foreach(module support geometry cell map control estimation pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

add_library(irbl_core STATIC)
add_library(irbl::core ALIAS irbl_core)
set_target_properties(irbl_core PROPERTIES EXPORT_NAME core OUTPUT_NAME irbl_core)
foreach(module ${IRBL_CORE_MODULES})
  target_sources(irbl_core PRIVATE $<TARGET_OBJECTS:irbl_core_${module}>)
endforeach()
target_include_directories(irbl_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(irbl_core PUBLIC Eigen3::Eigen)
target_compile_features(irbl_core PUBLIC cxx_std_20)

# The core headers compile in both modes their users have: as RT code (irbl_rt_code: no
# exceptions, no RTTI) and as tests and apps see them (exceptions and RTTI on). One translation
# unit including every header, built once per mode.
if(IRBL_BUILD_TESTS)
  file(GLOB_RECURSE core_headers CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/include
       ${CMAKE_CURRENT_SOURCE_DIR}/include/irbl/*.hpp)
  list(SORT core_headers)
  set(core_headers_tu "")
  foreach(header ${core_headers})
    string(APPEND core_headers_tu "#include \"${header}\"\n")
  endforeach()
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/all_core_headers.cpp CONTENT "${core_headers_tu}")
  foreach(mode rt eh)
    add_library(irbl_core_headers_${mode} OBJECT ${CMAKE_CURRENT_BINARY_DIR}/all_core_headers.cpp)
    target_link_libraries(irbl_core_headers_${mode} PRIVATE irbl_core)
    irbl_core_warnings(irbl_core_headers_${mode})
  endforeach()
  irbl_rt_code(irbl_core_headers_rt)
endif()

install(TARGETS irbl_core EXPORT irblTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# irbl_reference: NLopt-backed reference solvers for tests and offline tools. Never linked into the
# RT path (stock NLopt allocates on every nlopt_optimize call). One library per core module
# (core/reference/<module>/*.cpp -> irbl_reference_<module>), so a module's tests build alone;
# irbl_reference links them all. They see core headers but link no core objects themselves.
if(IRBL_WITH_REFERENCE)
  add_library(irbl_reference INTERFACE)
  foreach(module ${IRBL_CORE_MODULES})
    file(GLOB ref_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/${module}/*.cpp)
    if(ref_sources)
      add_library(irbl_reference_${module} STATIC ${ref_sources})
      target_include_directories(irbl_reference_${module} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/reference/include
                                                                 ${PROJECT_SOURCE_DIR}/core/include)
      target_link_libraries(irbl_reference_${module} PUBLIC Eigen3::Eigen NLopt::nlopt)
      irbl_warnings(irbl_reference_${module})
      target_link_libraries(irbl_reference INTERFACE irbl_reference_${module})
    endif()
  endforeach()
endif()
