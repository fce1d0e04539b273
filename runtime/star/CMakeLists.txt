# Semi-dense XFeat* (match_star): dense points per frame from the two dense graphs, mutual nearest
# neighbours on raw descriptors, fine_matcher refinement, and reference-frame tracking on those
# matches. The generated graphs come in through StarModelDesc, so this library does not link the
# generated model.
add_library(xfeat_star STATIC
  dense_extractor.cc
  star_matcher.cc
  star_reference_tracker.cc)
target_include_directories(xfeat_star PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_star PUBLIC xfeat_postprocess xfeat_match xfeat_threads xfeat_track)
# Positions and offsets must round like torch's separate float32 mul/div/add: a fused
# multiply-add (default on aarch64) would change the last bits.
target_compile_options(xfeat_star PRIVATE -ffp-contract=off)
