# Native build for the Intel NUC flight computer (i7-10750H class, Comet Lake). The binary must
# still run on any x86-64-v2 machine (CI VMs, older NUCs), so the ISA baseline is x86-64-v2 and
# only scheduling is tuned for the NUC's core: -march=x86-64-v2 -mtune=skylake (Comet Lake is a
# Skylake derivative). AVX2 is not assumed.
set(CMAKE_C_COMPILER gcc)
set(CMAKE_CXX_COMPILER g++)
set(CMAKE_CXX_FLAGS_INIT "-march=x86-64-v2 -mtune=skylake")
