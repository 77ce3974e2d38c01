# Every shell command of README.md works from this build (label e2e: make test-release runs it).
# The second test feeds the script a README with a broken command and expects that named.
if(TARGET irbl-sim AND TARGET irbl-flight)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(readme_cmd ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands.py
      --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} --source ${PROJECT_SOURCE_DIR})
  add_test(NAME readme_commands COMMAND ${readme_cmd} --work ${CMAKE_BINARY_DIR}/readme_commands)
  set_tests_properties(readme_commands PROPERTIES LABELS e2e TIMEOUT 1800 RUN_SERIAL TRUE)
  add_test(NAME readme_commands_catch_a_broken_one
    COMMAND ${readme_cmd} --work ${CMAKE_BINARY_DIR}/readme_commands_broken
            --readme ${CMAKE_CURRENT_SOURCE_DIR}/broken_readme.md)
  set_tests_properties(readme_commands_catch_a_broken_one PROPERTIES LABELS e2e TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "irbl-sim params --no-such-option: exit [1-9]")
endif()
