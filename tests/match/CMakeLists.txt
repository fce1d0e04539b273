# Matcher: the tile kernel against plain dot products, MNN semantics on hand-made descriptors
# (threshold, ties, tile boundaries, empty and single inputs), the golden MNN matches of the three
# golden pairs, and (own binary, it replaces operator new) no allocation per call.
xfeat_add_test(test_match
  SOURCES
    f32_similarity_argmax_tile_test.cc
    f32_similarity_tile_test.cc
    mnn_matcher_test.cc
    mnn_golden_test.cc
  LIBS xfeat_match xfeat_platform)
xfeat_add_test(test_match_no_allocation SOURCES mnn_no_allocation_test.cc LIBS xfeat_match)
# The SIMD tiles of this build (NEON on aarch64, AVX-512 with XFEAT_ISA=avx512): the similarity tile
# against the generic one, the fused argmax tile against the fold of the SIMD similarity tile.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  xfeat_add_test(test_match_simd SOURCES simd_similarity_argmax_tile_test.cc simd_similarity_tile_test.cc LIBS xfeat_match)
  target_compile_definitions(test_match_simd PRIVATE XFEAT_TEST_SIMILARITY_NEON=1)
elseif(XFEAT_ISA STREQUAL "avx512")
  xfeat_add_test(test_match_simd SOURCES simd_similarity_argmax_tile_test.cc simd_similarity_tile_test.cc
    LIBS xfeat_match xfeat_kernels)
endif()
