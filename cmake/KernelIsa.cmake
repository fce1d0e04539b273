# Kernel ISA of the generated graphs (codegen --isa, codegen/emit/kernel_selection.h): neon for
# aarch64 targets, whose builds compile runtime/kernels/arm/; on x86-64, avx512 when the build
# machine has AVX-512F (runtime/kernels/x86/; a graph refuses to run on a CPU without it),
# else generic (the portable kernels). Ops without a variant run the generic kernel either way.
set(_xfeat_x86 "^(x86_64|AMD64|amd64)$")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  set(_xfeat_isa_default neon)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "${_xfeat_x86}" AND NOT CMAKE_CROSSCOMPILING)
  include(CheckCXXSourceRuns)
  check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx512f\") ? 0 : 1; }"
    XFEAT_BUILD_CPU_HAS_AVX512F)
  if(XFEAT_BUILD_CPU_HAS_AVX512F)
    set(_xfeat_isa_default avx512)
  else()
    set(_xfeat_isa_default generic)
  endif()
else()
  set(_xfeat_isa_default generic)
endif()
set(XFEAT_ISA "${_xfeat_isa_default}" CACHE STRING "Kernels of the generated graph: generic, neon or avx512")
set_property(CACHE XFEAT_ISA PROPERTY STRINGS generic neon avx512)
if(NOT XFEAT_ISA MATCHES "^(generic|neon|avx512)$")
  message(FATAL_ERROR "XFEAT_ISA must be generic, neon or avx512, got '${XFEAT_ISA}'")
endif()
if(XFEAT_ISA STREQUAL "neon" AND NOT CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  message(FATAL_ERROR "XFEAT_ISA=neon needs an aarch64 target (CMAKE_SYSTEM_PROCESSOR is "
    "${CMAKE_SYSTEM_PROCESSOR}): the NEON kernels are built only there")
endif()
if(XFEAT_ISA STREQUAL "avx512" AND NOT CMAKE_SYSTEM_PROCESSOR MATCHES "${_xfeat_x86}")
  message(FATAL_ERROR "XFEAT_ISA=avx512 needs an x86-64 target (CMAKE_SYSTEM_PROCESSOR is "
    "${CMAKE_SYSTEM_PROCESSOR}): the AVX-512 kernels are built only there")
endif()
