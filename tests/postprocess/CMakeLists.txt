# Sparse keypoint post-processing: unit tests on hand-made maps (expected numbers computed once
# with PyTorch), no-heap check, and the six golden images end to end from the network maps; on
# aarch64 also the NEON descriptor sampler against the scalar one.
set(_postprocess_tests
  grid_sample_test.cc
  peak_candidates_test.cc
  top_k_test.cc
  sparse_keypoints_test.cc
  select_no_allocation_test.cc
  sparse_keypoints_golden_test.cc)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64|ARM64)$")
  list(APPEND _postprocess_tests neon_grid_sample_test.cc)
endif()
xfeat_add_test(test_postprocess
  SOURCES ${_postprocess_tests}
  LIBS xfeat_postprocess xfeat_kernels xfeat_platform)
