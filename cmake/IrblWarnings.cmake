# Warnings are errors on every target of ours (GCC 12 and Clang 14). Core adds -Wconversion.
function(irbl_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror -Wshadow -Wnon-virtual-dtor)
endfunction()
function(irbl_core_warnings target)
  irbl_warnings(${target})
  target_compile_options(${target} PRIVATE -Wconversion -Wsign-conversion -Wdouble-promotion)
endfunction()

# RT-path code (the core, the pure HAL codecs, the Linux drivers): the compiler refuses throw,
# try/catch, dynamic_cast and typeid there; errors are typed status returns. PRIVATE only: tests
# and apps link these libraries and keep exceptions (GoogleTest, CLI11, nlohmann_json need them),
# so the headers these targets publish must compile in both modes. Two consequences for the code
# that links them: nothing called back from RT code (TravelWorld, MpcSolver, hal:: interfaces) may
# throw through it, and no dynamic_cast/typeid on its classes (their vtables may carry no RTTI).
function(irbl_rt_code target)
  target_compile_options(${target} PRIVATE -fno-exceptions -fno-rtti)
endfunction()
