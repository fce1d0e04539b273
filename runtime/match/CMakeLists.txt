# Descriptor matching: mutual nearest neighbours on a blocked similarity matrix. The tile kernel
# is the generic specification for an optimised variant.
add_library(xfeat_match STATIC
  f32_similarity_tile.cc
  mnn_matcher.cc)
target_include_directories(xfeat_match PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(xfeat_match PUBLIC XFEAT_TOP_K=${XFEAT_TOP_K})
