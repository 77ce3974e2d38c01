# Warnings are errors on every target of ours (GCC 12 and Clang 14). Core adds -Wconversion.
function(irbl_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror -Wshadow -Wnon-virtual-dtor)
endfunction()
function(irbl_core_warnings target)
  irbl_warnings(${target})
  target_compile_options(${target} PRIVATE -Wconversion -Wsign-conversion -Wdouble-promotion)
endfunction()
