# On-device library. Kernels (generic = spec), post-processing, image helpers, the Extractor.
add_subdirectory(kernels)
add_subdirectory(threads)  # xfeat_threads: the static pool the graph's layers split over
add_subdirectory(postprocess)
add_subdirectory(image)
add_subdirectory(match)
add_subdirectory(track)
add_subdirectory(star)   # semi-dense XFeat*: xfeat_star

add_library(xfeat_runtime STATIC extractor.cc)
target_include_directories(xfeat_runtime PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(xfeat_runtime PUBLIC xfeat_kernels xfeat_threads xfeat_postprocess xfeat_image xfeat_match xfeat_track)
