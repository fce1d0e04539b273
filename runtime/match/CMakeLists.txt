# Descriptor matching: mutual nearest neighbours on a blocked similarity matrix. The tile kernel
# is the generic specification for an optimised variant.
add_library(xfeat_match STATIC
  f32_similarity_argmax_tile.cc
  f32_similarity_tile.cc
  mnn_matcher.cc)
target_include_directories(xfeat_match PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_match PUBLIC xfeat_threads)
# aarch64: the NEON tile (arm/); x86-64 builds whose graphs need AVX-512F anyway (XFEAT_ISA=avx512,
# cmake/KernelIsa.cmake): the AVX-512 tile (x86/). mnn_matcher.cc then calls it instead of the
# generic one. The plain similarity tiles are the reference the fused tiles' tests compare with.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  target_sources(xfeat_match PRIVATE arm/f32_similarity_argmax_tile__neon_8x8.cc arm/f32_similarity_tile__neon_4x16.cc)
  target_compile_definitions(xfeat_match PRIVATE XFEAT_MATCH_NEON=1)
elseif(XFEAT_ISA STREQUAL "avx512")
  target_sources(xfeat_match PRIVATE x86/f32_similarity_argmax_tile__avx512f_8x32.cc x86/f32_similarity_tile__avx512f_8x32.cc)
  set_source_files_properties(x86/f32_similarity_argmax_tile__avx512f_8x32.cc x86/f32_similarity_tile__avx512f_8x32.cc
    PROPERTIES COMPILE_OPTIONS -mavx512f)
  target_compile_definitions(xfeat_match PRIVATE XFEAT_MATCH_AVX512=1)
endif()
