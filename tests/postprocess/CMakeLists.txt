# Sparse keypoint post-processing: unit tests on hand-made maps (expected numbers computed once
# with PyTorch), no-heap check, and the six golden images end to end from the network maps.
xfeat_add_test(test_postprocess
  SOURCES
    grid_sample_test.cc
    peak_candidates_test.cc
    top_k_test.cc
    sparse_keypoints_test.cc
    select_no_allocation_test.cc
    sparse_keypoints_golden_test.cc
  LIBS xfeat_postprocess xfeat_kernels xfeat_platform)
