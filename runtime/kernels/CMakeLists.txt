# Compute kernels. generic/ is the specification: plain loops, one kernel per file, named after the
# function without its ISA suffix; optimised variants are tested against it.
add_library(xfeat_kernels STATIC
  generic/f32_add.cc
  generic/f32_avgpool4x4s4.cc
  generic/f32_conv1x1.cc
  generic/f32_conv3x3s1p1.cc
  generic/f32_conv3x3s2p1.cc
  generic/f32_instance_norm.cc
  generic/f32_l2norm_channels.cc
  generic/f32_resize_bilinear.cc
  generic/f32_sigmoid.cc
  generic/f32_softmax_heatmap8.cc
  generic/f32_space_to_depth8.cc
  generic/u8_to_f32.cc
)
target_include_directories(xfeat_kernels PUBLIC ${PROJECT_SOURCE_DIR})
