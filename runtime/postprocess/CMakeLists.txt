# Sparse keypoint post-processing: NMS peaks, grid sampling, top-k, descriptor gathering.
add_library(xfeat_postprocess STATIC
  peak_candidates.cc
  grid_sample.cc
  top_k.cc
  sparse_keypoints.cc)
target_include_directories(xfeat_postprocess PRIVATE ${PROJECT_SOURCE_DIR})
# The selection shares its scans and descriptors with the extractor's pool.
target_link_libraries(xfeat_postprocess PUBLIC xfeat_threads)
# Scores and descriptors must round like PyTorch's separate mul/add: a fused multiply-add
# (default on aarch64) would change the last bits and flip near-tied keypoint orders.
target_compile_options(xfeat_postprocess PRIVATE -ffp-contract=off)
# std::fma is a libm call on baseline x86-64 (no FMA instruction): on builds whose graph already
# requires AVX-512F (XFEAT_ISA=avx512; every such CPU has FMA3) it becomes one instruction. The
# same rounding either way: fma rounds once by definition.
if(XFEAT_ISA STREQUAL "avx512")
  target_compile_options(xfeat_postprocess PRIVATE -mfma)
endif()
# aarch64: the NEON descriptor sampler (arm/), which sparse_keypoints.cc then calls instead of the
# scalar one, bit-exact with it, so this build's keypoints and descriptors stay the reference's;
# and the candidates' scan skipping pixels below the threshold 16 at a time (peak_candidates.cc).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  target_sources(xfeat_postprocess PRIVATE arm/sample_bicubic_hwc__neon.cc arm/skip_blocks_below__neon.cc)
  target_compile_definitions(xfeat_postprocess PRIVATE XFEAT_POSTPROCESS_NEON=1)
endif()
