# Sparse keypoint post-processing: NMS peaks, grid sampling, top-k, descriptor gathering.
add_library(xfeat_postprocess STATIC
  peak_candidates.cc
  grid_sample.cc
  top_k.cc
  sparse_keypoints.cc)
target_include_directories(xfeat_postprocess PUBLIC ${PROJECT_SOURCE_DIR})
# Scores and descriptors must round like PyTorch's separate mul/add: a fused multiply-add
# (default on aarch64) would change the last bits and flip near-tied keypoint orders.
target_compile_options(xfeat_postprocess PRIVATE -ffp-contract=off)
