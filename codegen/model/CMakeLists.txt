# What the generator knows about XFeat: the layer table, named tensors and the BatchNorm-folded
# model. Pure C++ without dependencies, so it builds in cross builds too (the kernel tests use the
# layer table).
add_library(xfeat_codegen_model STATIC
  tensor_map.cc
  xfeat_architecture.cc
  folded_model.cc)
target_include_directories(xfeat_codegen_model PUBLIC ${PROJECT_SOURCE_DIR})
