# The kernel configuration table (kernel_config.h): op names, kernels, weight layouts, tiles, split
# rules. Dependency-free, so cross builds take it too (the kernel tests read it on every target).
add_library(xfeat_kernel_configs STATIC kernel_config.cc)
target_include_directories(xfeat_kernel_configs PUBLIC ${PROJECT_SOURCE_DIR})
